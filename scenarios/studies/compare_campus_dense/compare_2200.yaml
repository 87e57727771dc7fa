# compare_campus_dense/compare_2200.yaml: scenarios/studies/compare_campus_dense/compare.yaml (the
# whole ~265 m campus loop, teach at noon, a budget of 4000 keypoints for every kind, the learned
# keypoints from 2x2 windows) at 22:00 alone, the night time where the shipped setting has >= 6
# learned inliers on fewer than 99% of the keyframes of compare_campus.yaml. The drive is seeded
# first in its list, so it is not compare_campus.yaml's 22:00 drive. Results: README, "The whole
# loop with finer windows" under "Learned features". About 45 minutes here.
name: compare_campus_dense_2200
world: campus
place: {latitude_deg: 43.7822, longitude_deg: -79.4661, utc_offset_h: -4}
date: "2021-08-03"
teach: ["12:00"]
repeat: ["22:00"]
features: [sift, learned]
learned_input_divisor: 1  # the shipped half-size model on the full image (README)
learned_keypoint_window: 2
keypoints_with_depth: true
max_features: 4000
keyframe_spacing_m: 0.5
