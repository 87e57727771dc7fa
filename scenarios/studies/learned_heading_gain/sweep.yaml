# learned_heading_gain/sweep.yaml: scenarios/studies/learned_gyro_yaw_60m/sweep.yaml
# (the paper's lighting-change study on the whole campus loop, 40 repeat times, learned features
# for the map and localization, SIFT for VO with the wheels' distance and the gyro's heading,
# guided retries that reacquire, the window of corrections, bounded reacquisitions) with each
# localization taken moving the estimate's heading a tenth of the way to its own
# (prior_check.heading_gain: 0.1), its position whole, and the check against the prior in the
# ground plane (prior_check.planar: true). Learned localizations at dusk and in the fog are 1 to 4
# deg off in heading, and with the gyro the estimate kept the last one's error through the
# stretches without localizations; after 150 m on VO in the fog the estimate's height and tilt
# had drifted so far that the full 3D check refused correct localizations. The teach is the
# gyro_yaw sweep's (the same teach id). Results: README, "The whole loop at dusk" and "The
# heading-gain study, repeat by repeat".
#   vtrbench sweep scenarios/studies/learned_heading_gain/sweep.yaml --out out/paper_learned --jobs 2
#   vtrbench report out/paper_learned
# A few repeat times at a time into the same folder (a later call without --repeat runs the rest):
#   vtrbench sweep scenarios/studies/learned_heading_gain/sweep.yaml --out out/paper_learned --repeat "2021-08-09 06:45" --repeat "2021-08-03 12:04" --jobs 2
name: paper_lighting_change_learned_heading_gain
base: ../../sweep_paper_lighting_change_learned.yaml
grid:
  vo_wheel_scale: [true]
  vo_gyro_yaw: [true]
  prior_check.reacquire_max_m: [0.3]
  prior_check.heading_gain: [0.1]
  prior_check.planar: [true]
  prior_check.guided_retry_vo_m: [10]
  prior_check.guided_retry_reacquires: [true]
  prior_check.correction_window_m: [2]
