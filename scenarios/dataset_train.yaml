# dataset_train: training data for learned features. The two training worlds, 70 m of
# each route, driven at 11 conditions on two dates at UTIAS (the place of quickstart.yaml): night
# with headlights, pre-dawn and dawn fog, low sun (flare) morning and evening, and day. 140-141
# vertices x 22 runs = 3091 frames (1.13 GB, 11 min 34 s here on the HDR renderer); pairs join
# different runs of a world within 3 vertices (1.5 m). Never list a test world here (campus,
# field, parking_lot, offroad, proving_ground): LoadDatasetConfig refuses them.
# Sun elevations (vtrbench sun): Aug 3 05:30 -7.0 deg, 06:00 -2.3, 07:00 7.7, 19:30 10.8,
# 20:30 0.5; Oct 15 08:15 6.6, 17:45 7.6.
name: dataset_train
place: {latitude_deg: 43.7822, longitude_deg: -79.4661, utc_offset_h: -4}
worlds:
  - {world: train_meadow, route: {from_m: 120, length_m: 70}}
  - {world: train_yard, route: {from_m: 60, length_m: 70}}
conditions:
  - {datetime: "2021-08-03 01:00", headlights: "on"}
  - {datetime: "2021-08-03 05:30", fog_density_per_m: 0.03}
  - {datetime: "2021-08-03 06:00", fog_density_per_m: 0.015}
  - {datetime: "2021-08-03 07:00"}
  - {datetime: "2021-08-03 12:00"}
  - {datetime: "2021-08-03 19:30"}
  - {datetime: "2021-08-03 20:30"}
  - {datetime: "2021-08-03 23:00", headlights: "on"}
  - {datetime: "2021-10-15 08:15"}
  - {datetime: "2021-10-15 15:00"}
  - {datetime: "2021-10-15 17:45"}
vertex_spacing_m: 0.5
speed_mps: 1.0
max_lateral_offset_m: 0.4
max_heading_jitter_deg: 3.0
pairs: {train: 20000, validation: 4000, max_vertex_offset: 3}
# Blocks of 14 m along each route part; the fifth (56-70 m) is validation; 2 m guard bands.
validation: {block_m: 14, every: 5, guard_m: 2}
seed: 1
