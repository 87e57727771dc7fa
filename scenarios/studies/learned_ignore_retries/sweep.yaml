# learned_ignore_retries/sweep.yaml: scenarios/studies/learned_heading_gain/sweep.yaml
# (the paper's lighting-change study on the whole campus loop, 40 repeat times, learned features
# for the map and localization, SIFT for VO with the wheels' distance and the gyro's heading,
# guided retries that reacquire, the window of corrections, bounded reacquisitions, a heading gain
# of 0.1, the check in the ground plane) with the bound on reacquisitions growing with the
# distance on VO since the last localization taken that was not a guided retry's answer
# (prior_check.reacquire_max_ignores_retries: true). With the sun ahead, guided retries taken
# every few metres, near a prior walking away, kept that bound near 0.3 m while the right answers
# were refused. The teach is the gyro_yaw sweep's (the same teach id). Results: README, "Guided
# retries and the reacquisition bound".
#   vtrbench sweep scenarios/studies/learned_ignore_retries/sweep.yaml --out out/paper_ignore_retries --jobs 2
#   vtrbench report out/paper_ignore_retries
# A few repeat times at a time into the same folder (a later call without --repeat runs the rest):
#   vtrbench sweep scenarios/studies/learned_ignore_retries/sweep.yaml --out out/paper_ignore_retries --repeat "2021-08-09 06:45" --jobs 2
name: paper_lighting_change_learned_ignore_retries
scenario: ../../paper_lighting_change.yaml
split_repeats: true
grid:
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
  vo_wheel_scale: [true]
  vo_gyro_yaw: [true]
  prior_check.reacquire_max_m: [0.3]
  prior_check.heading_gain: [0.1]
  prior_check.planar: [true]
  prior_check.guided_retry_vo_m: [10]
  prior_check.guided_retry_reacquires: [true]
  prior_check.correction_window_m: [2]
  prior_check.reacquire_max_ignores_retries: [true]
