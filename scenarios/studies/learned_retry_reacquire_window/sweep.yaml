# learned_retry_reacquire_window/sweep.yaml: sweep_paper_lighting_change_learned.yaml
# (the paper's lighting-change study on the whole campus loop, 40 repeat times, learned features
# for the map and localization, SIFT for VO) with three prior-check options together:
# - guided retries up to 10 m of VO since the last localization taken (guided_retry_vo_m);
# - a refused guided retry, where the unguided match found nothing, waits and can be confirmed
#   as a reacquisition (guided_retry_reacquires);
# - the corrections taken over the last 2 m of VO are checked together (correction_window_m).
# The prior check is not part of the teach, so these runs share the teach of
# sweep_paper_lighting_change_learned.yaml: give both the same --out and it is taught once.
# Results: README, "Retries that reacquire, and the window".
#   vtrbench sweep scenarios/studies/learned_retry_reacquire_window/sweep.yaml --out out/paper_learned --jobs 2
#   vtrbench report out/paper_learned
name: paper_lighting_change_learned_retry_reacquire_window
base: ../learned_guided_retry/sweep.yaml
grid:
  prior_check.guided_retry_reacquires: [true]
  prior_check.correction_window_m: [2]
