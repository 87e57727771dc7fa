# compare_campus: the offline feature comparison on the campus loop (unseen in training): teach at
# noon, localize every keyframe of drives at night, dawn, low sun, noon, afternoon, sun flare and
# dusk against it (the paper's Table I in simulation). The whole ~265 m loop at 8 conditions:
# the time here is in the README, most of it the learned features' extraction and match refinement.
name: compare_campus
world: campus
place: {latitude_deg: 43.7822, longitude_deg: -79.4661, utc_offset_h: -4}
date: "2021-08-03"
teach: ["12:00"]
repeat: ["03:00", "05:50", "07:16", "12:00", "16:00", "19:57", "22:00"]
features: [sift, orb, learned]
learned_input_divisor: 1  # the shipped half-size model on the full image (README)
learned_keypoint_window: 4  # its 1000 best-scored keypoints of one per 4x4 window (README)
keypoints_with_depth: true  # each kind's 1000 keypoints where stereo gives a depth (README)
keyframe_spacing_m: 0.5
