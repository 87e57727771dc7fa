# fast_adam.yaml with the correspondence loss alone: no keypoint loss and no pose loss.
#   vtrbench train scenarios/studies/learned_training_speed/correspondence_only.yaml --data data/train \
#     --out ARM
base: fast_adam.yaml
pose_loss_from_epoch: 1000
loss:
  keypoint_weight: 0.0
