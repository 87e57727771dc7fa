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
base: ../learned_heading_gain/sweep.yaml
grid:
  prior_check.reacquire_max_ignores_retries: [true]
