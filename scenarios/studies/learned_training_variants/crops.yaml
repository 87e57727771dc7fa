# finetune.yaml with the target crop of each pair drawn independently of the source crop
# (independent_crops), so that descriptors cannot match by their position in the crop.
#   vtrbench train scenarios/studies/learned_training_variants/crops.yaml --data data/train \
#     --out crops_out
base: finetune.yaml
independent_crops: true
time_limit_min: 55
seed: 3
