# paper_lighting_change: the closed-loop lighting-change experiment of the deep-learned-features
# VT&R paper in simulation: the whole campus loop (~265 m), taught on 2021-08-02 at 12:14 at UTIAS,
# Toronto, then repeated 40 times from 03:08 to 22:18 on 2021-08-03 and 2021-08-09 (the times of
# tests/data/paper_lighting_change_repeats.csv), at up to 0.8 m/s. About 40 x 6 minutes of
# simulated driving: run it as a sweep or overnight.
name: paper_lighting_change
world: campus
place: {latitude_deg: 43.7822, longitude_deg: -79.4661, utc_offset_h: -4}
teach: "2021-08-02 12:14"
repeats:
  datetimes: [
    "2021-08-09 03:08", "2021-08-09 03:57", "2021-08-09 04:55", "2021-08-09 05:33",
    "2021-08-09 05:50", "2021-08-09 06:04", "2021-08-09 06:21", "2021-08-09 06:45",
    "2021-08-03 07:16", "2021-08-09 07:19", "2021-08-03 07:33", "2021-08-09 07:49",
    "2021-08-03 07:54", "2021-08-09 08:04", "2021-08-09 08:54", "2021-08-03 08:58",
    "2021-08-03 09:30", "2021-08-09 09:59", "2021-08-03 10:41", "2021-08-09 11:01",
    "2021-08-03 11:03", "2021-08-03 12:04", "2021-08-09 12:25", "2021-08-03 13:01",
    "2021-08-03 13:14", "2021-08-03 14:00", "2021-08-03 14:58", "2021-08-03 16:00",
    "2021-08-03 17:06", "2021-08-03 17:56", "2021-08-03 18:16", "2021-08-03 18:43",
    "2021-08-03 19:11", "2021-08-03 19:35", "2021-08-03 19:57", "2021-08-03 20:15",
    "2021-08-03 20:51", "2021-08-03 21:21", "2021-08-03 21:53", "2021-08-03 22:18"]
features: sift
controller: {type: mpc, max_speed_mps: 0.8}
teach_speed_mps: 0.8
corridor_m: 1.5
images_per_repeat: 4
