# compare_campus_dense/compare.yaml: compare_campus.yaml (the whole ~265 m campus loop, teach at
# noon) at night (03:00) and in the low sun (07:16), the two conditions where its learned features
# are to have more median inliers than SIFT, with
# scenarios/studies/learned_dense_keypoints/compare.yaml's setting: a budget of 4000 keypoints for
# every kind and the learned keypoints taken from 2x2 windows of the network's keypoint logits,
# against SIFT with the same budget. The 07:16 drive is seeded by its place in the list (second), so
# it is not compare_campus.yaml's 07:16 drive. Results: README, "The whole loop with finer windows"
# under "Learned features". About 75 minutes here and 6 GB of memory (a map vertex holds about 4
# MB).
name: compare_campus_dense
world: campus
place: {latitude_deg: 43.7822, longitude_deg: -79.4661, utc_offset_h: -4}
date: "2021-08-03"
teach: ["12:00"]
repeat: ["03:00", "07:16"]
features: [sift, learned]
learned_input_divisor: 1  # the shipped half-size model on the full image (README)
learned_keypoint_window: 2
keypoints_with_depth: true
max_features: 4000
keyframe_spacing_m: 0.5
