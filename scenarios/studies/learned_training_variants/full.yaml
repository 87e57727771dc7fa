# finetune.yaml on full-size images (input_divisor 1), the scale at which the localizer runs the
# model: the 192x144 crops then cover 14% of the 512x384 image (at half size, 56%), at the same
# cost a step.
#   vtrbench train scenarios/studies/learned_training_variants/full.yaml --data data/train \
#     --out full_out
base: finetune.yaml
input_divisor: 1
max_epochs: 30
patience_epochs: 30
time_limit_min: 60
seed: 3
