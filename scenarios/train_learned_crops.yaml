# Fine tuning of the shipped learned-feature model with the target crop of each pair drawn
# independently of the source crop (independent_crops), so that descriptors cannot match by their
# position in the crop, on a regenerated scenarios/dataset_train.yaml dataset (training worlds
# only):
#   vtrbench dataset scenarios/dataset_train.yaml --out data/train
#   vtrbench train scenarios/train_learned_crops.yaml --data data/train --out crops_out
# Otherwise the settings of train_learned_finetune.yaml. The time limit counts per invocation: run
# the same command again to continue.
initial_model: ../localization/learned/model/unet_m8.pt
width: 8
input_divisor: 2
crop_width: 192
crop_height: 144
independent_crops: true
batch_size: 3
learning_rate: 2.5e-4
gradient_clip_norm: 2.0
max_epochs: 60
pairs_per_epoch: 240
validation_pairs: 60
patience_epochs: 50
pose_loss_from_epoch: 1
time_limit_min: 55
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
