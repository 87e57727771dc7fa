# learned_guided/sweep.yaml: sweep_paper_lighting_change_learned.yaml (the
# paper's lighting-change study on the whole campus loop, 40 repeat times, learned features for
# the map and localization, SIFT for VO) with localization matching kept guided by the VO prior
# for 10 m of VO after a failure or a refusal (prior_check.guided_vo_m). The prior check is not
# part of the teach, so these runs share the teach of sweep_paper_lighting_change_learned.yaml:
# give both the same --out and it is taught once. About 30 min a repeat, two at a time here.
# Of the four repeats run with it here, 12:04 and 08-09 03:57 drove the loop (they leave the
# corridor unguided) and 08-09 06:45 and 05:50 did not (they drive it unguided): README, "Guided
# for 10 m".
#   vtrbench sweep scenarios/studies/learned_guided/sweep.yaml --out out/paper_learned --jobs 2
#   vtrbench report out/paper_learned
name: paper_lighting_change_learned_guided
base: ../../sweep_paper_lighting_change_learned.yaml
grid:
  prior_check.guided_vo_m: [10]
