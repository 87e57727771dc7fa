# compare_quick: the campus comparison on the first 40 m of the loop (road), keyframes every 0.5 m:
# about ten minutes here.
name: compare_quick_learned
world: campus
place: {latitude_deg: 43.7822, longitude_deg: -79.4661, utc_offset_h: -4}
date: "2021-08-03"
teach: ["12:00"]
repeat: ["03:00", "05:50", "07:16", "12:00", "16:00", "19:57", "22:00"]
features: [learned]
learned_input_divisor: 1  # the shipped half-size model on the full image (README)
learned_keypoint_window: 4  # its 1000 best-scored keypoints of one per 4x4 window (README)
keypoints_with_depth: true  # each kind's 1000 keypoints where stereo gives a depth (README)
route: {from_m: 0, length_m: 40}
keyframe_spacing_m: 0.5
