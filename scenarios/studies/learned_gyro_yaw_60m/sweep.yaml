# learned_gyro_yaw_60m/sweep.yaml: scenarios/studies/learned_wheel_scale/sweep.yaml
# (the paper's lighting-change study on the whole campus loop, 40 repeat times, learned features
# for the map and localization, SIFT for VO with the wheels' distance, guided retries that
# reacquire and the window of corrections) with VO's heading from the gyro (vo_gyro_yaw), in the
# teach and in the repeats, and reacquisitions bounded (prior_check.reacquire_max_m: 0.3 m plus
# correction_per_vo_m per metre on VO). At dusk without localizations VO's heading drifted 1.6 deg
# in 30 m, and confirmed wrong localizations, a metre off, reacquired an estimate that was right.
# VO is part of the teach, so this sweep teaches its own.
# Results: README, "Dusk, 20:51".
#   vtrbench sweep scenarios/studies/learned_gyro_yaw_60m/sweep.yaml --out out/paper_learned --jobs 2
#   vtrbench report out/paper_learned
name: paper_lighting_change_learned_gyro_yaw
base: ../../sweep_paper_lighting_change_learned.yaml
grid:
  vo_wheel_scale: [true]
  vo_gyro_yaw: [true]
  prior_check.reacquire_max_m: [0.3]
  prior_check.guided_retry_vo_m: [10]
  prior_check.guided_retry_reacquires: [true]
  prior_check.correction_window_m: [2]
