# train_yard: a training world (no layout shared with the test worlds). A ~240 m route through an
# industrial yard: warehouses, shipping containers, a loading road with markings, lamp posts,
# parked vans, pallets and a few trees. Coordinates: x east, y north, metres.
name: train_yard
training: true  # vtrbench dataset takes this world
seed: 4242
extent_m: 110
texture_size_px: 512
ground:
  size_m: [300, 300]
  texture: concrete
  tile_m: 5
route:
  points: [[0, 0], [50, 0], [70, 20], [70, 55], [30, 55], [10, 35], [-20, 35]]
  corner_radius_m: 7
  surface: none
objects:
  - {kind: building, name: warehouse_a, position: [25, -18], size: [50, 20, 10], texture: facade}
  - {kind: building, name: warehouse_b, position: [92, 38], size: [22, 40, 12], texture: brick}
  - {kind: building, name: office, position: [40, 78], size: [30, 14, 14], texture: facade}
  - {kind: building, name: workshop, position: [-25, 55], size: [20, 16, 7], texture: brick}
  - {kind: road, name: loading_road, points: [[-30, 0], [50, 0], [70, 20], [70, 65]],
     width_m: 6, corner_radius_m: 7, dashed: false, texture: asphalt}
  - {kind: marking, points: [[20, -2.2], [20, 2.2]], width_m: 0.3, colour: [0.95, 0.8, 0.2]}
  - {kind: marking, points: [[-10, 31], [25, 31]], width_m: 0.15, dashed: true}
  - {kind: lamp, position: [10, 4.5], height_m: 9, yaw_deg: -90}
  - {kind: lamp, position: [40, 4.5], height_m: 9, yaw_deg: -90}
  - {kind: lamp, position: [75, 40], height_m: 9, yaw_deg: 180}
  - {kind: tree, position: [0, 48], height_m: 7, crown_radius_m: 2.2}
  - {kind: tree, position: [48, 38], height_m: 8, crown_radius_m: 2.5}
generate:
  # Stacks of shipping containers (coloured metal boxes) in the yard's middle.
  - {layout: row, object: {kind: box, size: [6.1, 2.44, 2.6], texture: metal}, from: [22, 14],
     to: [52, 14], spacing_m: 6.8, fill: 0.85, jitter_m: 0.2, yaw_jitter_deg: 3}
  - {layout: row, object: {kind: box, size: [6.1, 2.44, 2.6], texture: metal}, from: [25, 19],
     to: [50, 19], spacing_m: 6.8, fill: 0.7, jitter_m: 0.2, yaw_jitter_deg: 3}
  - {layout: row, object: {kind: car, yaw_deg: 90, colour: [0.9, 0.9, 0.92]}, from: [20, 40],
     to: [40, 40], spacing_m: 3.0, fill: 0.7, jitter_m: 0.1}
  - {layout: scatter, object: {kind: box, size: [1.2, 1.0, 0.9], texture: bark}, count: 14,
     region: [-25, 8, 65, 50], route_clearance_m: 3, min_spacing_m: 2, yaw_jitter_deg: 40}
  - {layout: scatter, object: {kind: tree, height_m: 9, crown_radius_m: 2.6}, count: 20,
     region: [-60, -50, 130, 110], route_clearance_m: 12, min_spacing_m: 8, scale: [0.7, 1.3]}
