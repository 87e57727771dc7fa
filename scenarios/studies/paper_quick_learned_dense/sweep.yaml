# paper_quick_learned_dense/sweep.yaml: sweep_paper_quick_learned.yaml (the first 12 m of the campus
# loop at 6 of the paper's repeat times, learned features for the map and localization, SIFT for VO)
# with the learned keypoints of 2x2 windows (learned_keypoint_window 2) and a budget of 4000 of them
# for the map and localization (localization_max_features; VO keeps 1000): the setting that gives
# the learned features more inliers than SIFT at night and at low sun offline (README, "Learned
# features"), here in the closed loop. Each localization matches its live keypoints against several
# map vertices, so matching costs about 0.2 s per vertex (vtrbench bench --max-features 4000)
# against about 15 ms with 1000. Another teach than the shipped sweep's.
#   vtrbench sweep scenarios/studies/paper_quick_learned_dense/sweep.yaml --out out/paper_quick_dense --jobs 2
#   vtrbench report out/paper_quick_dense
name: paper_quick_learned_dense
base: ../../sweep_paper_quick_learned.yaml
grid:
  learned_keypoint_window: [2]
  localization_max_features: [4000]
