# Fine tuning of the shipped learned-feature model on full-size images, the scale at which the
# localizer runs it (learned_input_divisor: 1 in the scenario and comparison files). Data: a
# regenerated scenarios/dataset_train.yaml (training worlds only):
#   vtrbench dataset scenarios/dataset_train.yaml --out data/train
#   vtrbench train scenarios/train_learned_full.yaml --data data/train --out full_out
# The settings of train_learned_finetune.yaml with input_divisor 1: the 192x144 crops now cover
# 14% of the 512x384 image (at half size, 56%), at the same cost a step. The time limit counts
# per invocation: run the same command again to continue.
initial_model: ../localization/learned/model/unet_m8.pt
width: 8
input_divisor: 1
crop_width: 192
crop_height: 144
batch_size: 3
learning_rate: 2.5e-4
gradient_clip_norm: 2.0
max_epochs: 30
pairs_per_epoch: 240
validation_pairs: 60
patience_epochs: 30
pose_loss_from_epoch: 1
time_limit_min: 60
seed: 3
device: auto
threads: 2
loss:
  temperature: 0.01
  keypoint_weight: 2.5
  pose_weight_x: 1.0
  pose_weight_y: 50.0
  pose_weight_yaw: 10.0
  outlier_tolerance_m: 3.0
  min_pose_inliers: 6
  correspondence_weight: 0.0
