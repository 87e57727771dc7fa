# learned_wheel_scale/sweep.yaml: scenarios/studies/learned_retry_reacquire_window/sweep.yaml
# (the paper's lighting-change study on the whole campus loop, 40 repeat times, learned features
# for the map and localization, SIFT for VO, guided retries that reacquire and the window of
# corrections) with VO's travel scaled to the wheels' (vo_wheel_scale), in the teach and in the
# repeats. Where VO has few inliers it measures travel short (the lawn of the north leg, 4 to 8%
# per 10 m), and a repeat that drives there without localizing inherits the map's error.
# VO is part of the teach, so this sweep teaches its own.
# Results: README, "Why the prior drifted on the lawn".
#   vtrbench sweep scenarios/studies/learned_wheel_scale/sweep.yaml --out out/paper_learned --jobs 2
#   vtrbench report out/paper_learned
name: paper_lighting_change_learned_wheel_scale
base: ../../sweep_paper_lighting_change_learned.yaml
grid:
  vo_wheel_scale: [true]
  prior_check.guided_retry_vo_m: [10]
  prior_check.guided_retry_reacquires: [true]
  prior_check.correction_window_m: [2]
