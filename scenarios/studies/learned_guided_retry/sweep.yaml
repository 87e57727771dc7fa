# learned_guided_retry/sweep.yaml: sweep_paper_lighting_change_learned.yaml (the
# paper's lighting-change study on the whole campus loop, 40 repeat times, learned features for
# the map and localization, SIFT for VO) with a guided retry: after a failure or a refusal each
# keyframe is matched unguided first, and matched again guided by the VO prior when that match
# fails or is refused, up to 10 m of VO since the last localization taken
# (prior_check.guided_retry_vo_m). The prior check is not part of the teach, so these runs share
# the teach of sweep_paper_lighting_change_learned.yaml: give both the same --out and it is taught
# once. Results: README, "Guided retries".
#   vtrbench sweep scenarios/studies/learned_guided_retry/sweep.yaml --out out/paper_learned --jobs 2
#   vtrbench report out/paper_learned
name: paper_lighting_change_learned_guided_retry
base: ../../sweep_paper_lighting_change_learned.yaml
grid:
  prior_check.guided_retry_vo_m: [10]
