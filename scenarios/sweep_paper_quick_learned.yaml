# sweep_paper_quick_learned: sweep_paper_quick.yaml with the learned features for the map and
# localization (SIFT for VO): the first 12 m of the campus loop at 6 of the paper's repeat times.
# The shipped model (trained at half size) runs on the full image (learned_input_divisor 1) with
# its 1000 best-scored keypoints of one per 4x4 window (learned_keypoint_window 4) among those
# where stereo gives a depth (keypoints_with_depth, for SIFT VO too), and the prior
# check refuses corrections over 0.15 m, half the keyframe spacing, so that "no motion since the
# last keyframe" answers are refused; refused localizations, and the first, are taken only when
# one 1.5 m further on agrees (reacquire_distance_m; README: at 0.5 m a repeated wrong answer on
# the whole loop's lawn at dusk was taken). A localization needs 25 live inliers
# (localization_min_inliers): in dense fog the learned features' many mutual matches give chance
# consensus sets of 15 to 23. VO predicts the frames it cannot track from the wheels
# (wheel_odometry), with the heading from a yaw-rate gyro (gyro), so that the estimate turns with
# the robot where the fog hides everything, and treats as untracked the frames whose motion the
# wheels contradict (vo_wheel_check).
#   vtrbench sweep scenarios/sweep_paper_quick_learned.yaml --out out/paper_quick_learned --jobs 2
#   vtrbench report out/paper_quick_learned
name: paper_quick_learned
scenario: paper_lighting_change.yaml
repeats:
  datetimes: ["2021-08-09 03:08", "2021-08-09 05:50", "2021-08-03 07:16", "2021-08-03 12:04",
              "2021-08-03 19:57", "2021-08-03 20:51"]
split_repeats: true
grid:
  route.length_m: [12]
  localization_features: [learned]
  learned_input_divisor: [1]
  learned_keypoint_window: [4]
  keypoints_with_depth: [true]
  prior_check.max_correction_m: [0.15]
  prior_check.reacquire_distance_m: [1.5]
  localization_min_inliers: [25]
  wheel_odometry: [true]
  gyro: [true]
  vo_wheel_check: [true]
