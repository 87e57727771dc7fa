# train_meadow: a training world (no layout shared with the test worlds). A ~300 m figure through a
# hilly meadow with orchards, sheds, stone walls, a hedge and a pond-side track.
# Coordinates: x east, y north, metres.
name: train_meadow
training: true  # vtrbench dataset takes this world
seed: 9001
extent_m: 120
texture_size_px: 512
ground:
  size_m: [240, 220]
  texture: grass
  tile_m: 2.5
  terrain: {amplitude_m: 1.0, wavelength_m: 35, resolution_m: 1.5, octaves: 3}
route:
  points: [[0, 0], [35, 8], [60, 35], [45, 70], [10, 80], [-25, 60], [-30, 25]]
  closed: true
  corner_radius_m: 10
  surface: gravel
  width_m: 2.0
objects:
  - {kind: building, name: shed_a, position: [25, 35], size: [8, 6, 4], yaw_deg: -15, texture: bark}
  - {kind: building, name: shed_b, position: [-48, 70], size: [10, 7, 5], yaw_deg: 35, texture: brick}
  - {kind: building, name: stable, position: [85, 60], size: [20, 9, 7], yaw_deg: 80, texture: facade}
  - {kind: box, name: wall_a, position: [10, -10, 0.6], size: [40, 0.6, 1.2], yaw_deg: 12, texture: stone}
  - {kind: box, name: wall_b, position: [72, 20, 0.6], size: [0.6, 30, 1.2], texture: stone}
  - {kind: box, name: water_tank, position: [-12, 40, 1.5], size: [3, 3, 3], texture: metal}
  - {kind: fence, name: pen, from: [-20, 95], to: [40, 100], height_m: 1.5}
generate:
  - {layout: row, object: {kind: tree, height_m: 5, crown_radius_m: 1.6}, from: [-10, 30],
     to: [30, 55], spacing_m: 5, fill: 0.9, jitter_m: 0.4, scale: [0.8, 1.2]}
  - {layout: row, object: {kind: tree, height_m: 5, crown_radius_m: 1.6}, from: [-6, 24],
     to: [34, 49], spacing_m: 5, fill: 0.9, jitter_m: 0.4, scale: [0.8, 1.2]}
  - {layout: row, object: {kind: bush, radius_m: 0.8, height_m: 1.6}, from: [-60, -20],
     to: [90, -20], spacing_m: 1.5, fill: 0.95, jitter_m: 0.2, scale: [0.8, 1.3]}
  - {layout: scatter, object: {kind: tree, height_m: 11, crown_radius_m: 3.2}, count: 35,
     region: [-100, -60, 120, 110], route_clearance_m: 7, min_spacing_m: 8, scale: [0.6, 1.4]}
  - {layout: scatter, object: {kind: rock, radius_m: 0.6}, count: 25,
     region: [-60, -15, 90, 100], route_clearance_m: 2.5, min_spacing_m: 4, scale: [0.5, 2.0]}
  - {layout: scatter, object: {kind: tall_grass, radius_m: 2, height_m: 0.7}, count: 25,
     region: [-60, -15, 90, 100], route_clearance_m: 3.2, min_spacing_m: 5, scale: [0.7, 1.4]}
  - {layout: row, object: {kind: pole, height_m: 8, radius_m: 0.12, texture: bark},
     from: [-80, 110], to: [100, 110], spacing_m: 25}
