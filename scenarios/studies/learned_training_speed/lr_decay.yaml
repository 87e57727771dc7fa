# Stage three: fine_tune.yaml from its best model (fine_tune_model.pt, its epoch 28) with Adam at
# 1.5e-4 instead of 5e-4.
#   vtrbench train scenarios/studies/learned_training_speed/lr_decay.yaml --data data/train \
#     --out lr_decay
base: fine_tune.yaml
initial_model: fine_tune_model.pt
learning_rate: 1.5e-4
time_limit_min: 45
