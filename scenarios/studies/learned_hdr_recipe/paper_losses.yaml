# The shipped recipe (train_learned.yaml: the paper's losses) on the HDR dataset, with 150
# validation pairs across the lighting groups, on one thread (the arms ran side by side):
#   vtrbench train scenarios/studies/learned_hdr_recipe/paper_losses.yaml --data data/train \
#     --out paper_losses
base: ../../train_learned.yaml
validation_pairs: 150
time_limit_min: 55
threads: 1
