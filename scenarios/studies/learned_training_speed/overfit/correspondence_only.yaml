# overfit.yaml with the correspondence loss alone (no keypoint loss, no pose loss), 40 epochs.
base: overfit.yaml
max_epochs: 40
pose_loss_from_epoch: 1000
loss:
  keypoint_weight: 0.0
