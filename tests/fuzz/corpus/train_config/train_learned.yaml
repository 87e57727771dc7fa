# Training of the shipped learned-feature model (localization/learned/model/unet_m8.pt) on the
# dataset of scenarios/dataset_train.yaml (training worlds only):
#   vtrbench dataset scenarios/dataset_train.yaml --out data/train
#   vtrbench train scenarios/train_learned.yaml --data data/train --out train_out
# Sized for 2 CPU cores: width 8 instead of 16 and images at half size (256x192), cropped to
# 192x144 for training; about a minute an epoch here. The time limit counts per invocation: run
# the same command again to continue. On a GPU, raise width, time and pairs.
width: 8
input_divisor: 2
crop_width: 192
crop_height: 144
batch_size: 3
learning_rate: 5.0e-4
gradient_clip_norm: 2.0
max_epochs: 60
pairs_per_epoch: 240
validation_pairs: 60
patience_epochs: 50
pose_loss_from_epoch: 2
time_limit_min: 50
seed: 1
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
  # An addition to the paper's losses (README, "Learned features"); 0: the paper's losses only.
  correspondence_weight: 0.0
