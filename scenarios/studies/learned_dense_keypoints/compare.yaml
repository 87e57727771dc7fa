# learned_dense_keypoints/compare.yaml: compare_quick.yaml (the first 40 m of campus, keyframes
# every 0.5 m) with a budget of 4000 keypoints for every kind and the learned keypoints taken from
# 2x2 windows of the network's keypoint logits (the best 4000 of 49,152 on the full image), against
# SIFT with the same budget (SIFT finds fewer than 1000 keypoints with a depth on most keyframes of
# this road, so the budget binds only the learned features). Results: README, "Finer windows and a
# larger budget". About an hour here.
name: compare_quick_dense
world: campus
place: {latitude_deg: 43.7822, longitude_deg: -79.4661, utc_offset_h: -4}
date: "2021-08-03"
teach: ["12:00"]
repeat: ["03:00", "05:50", "07:16", "12:00", "16:00", "19:57", "22:00"]
features: [sift, learned]
learned_input_divisor: 1  # the shipped half-size model on the full image (README)
learned_keypoint_window: 2
keypoints_with_depth: true
max_features: 4000
route: {from_m: 0, length_m: 40}
keyframe_spacing_m: 0.5
