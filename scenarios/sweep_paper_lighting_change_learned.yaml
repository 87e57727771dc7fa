# sweep_paper_lighting_change_learned: the paper's lighting-change study (the whole campus loop,
# 40 repeat times; sweep_paper_lighting_change.yaml) with the learned features for the map and
# localization and SIFT for VO, in the settings of sweep_paper_quick_learned.yaml: the shipped
# model on the full image, keypoints from 4x4 windows where stereo gives a depth, corrections
# over 0.15 m refused and confirmed over 1.5 m, 25 live inliers a localization, VO's untracked
# frames (and those the wheels contradict) predicted from the wheels with a gyro's heading. The
# runs share one teach (about 13 min here); each repeat took about 30 min, two at a time on the 2
# cores: about 10 h in all, so run it on a cluster (tools/slurm/submit_sweep.sh) or overnight.
#   vtrbench sweep scenarios/sweep_paper_lighting_change_learned.yaml --out out/paper_learned --jobs 2
#   vtrbench report out/paper_learned
name: paper_lighting_change_learned
scenario: paper_lighting_change.yaml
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
