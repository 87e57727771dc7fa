# Fine tuning of the shipped learned-feature model on a regenerated scenarios/dataset_train.yaml
# dataset (training worlds only):
#   vtrbench dataset scenarios/dataset_train.yaml --out data/train
#   vtrbench train scenarios/studies/learned_training_variants/finetune.yaml --data data/train \
#     --out finetune_out
# The settings of train_learned.yaml, started from the shipped model (initial_model, relative to
# this file) at a lower learning rate with the pose loss on from the first epoch.
base: ../../train_learned.yaml
initial_model: ../../../localization/learned/model/unet_m8.pt
learning_rate: 2.5e-4
pose_loss_from_epoch: 1
time_limit_min: 70
seed: 2
