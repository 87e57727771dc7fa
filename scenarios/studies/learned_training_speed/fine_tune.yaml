# Stage two: the paper's keypoint and pose losses added to the correspondence loss, starting from
# the best model of correspondence_only.yaml (correspondence_only_model.pt, its epoch 22), with
# Adam at 5e-4 instead of 2e-3.
#   vtrbench train scenarios/studies/learned_training_speed/fine_tune.yaml --data data/train \
#     --out fine_tune
base: correspondence_only.yaml
initial_model: correspondence_only_model.pt
learning_rate: 5.0e-4
pose_loss_from_epoch: 1
time_limit_min: 150
loss:
  keypoint_weight: 2.5
