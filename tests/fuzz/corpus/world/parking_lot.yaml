# parking_lot: a ~220 m serpentine through the aisles of a parking lot: rows of parked cars with
# painted stalls, kerbed islands with lamp posts and small trees, a shopping centre and trees around
# it. Coordinates: x east, y north, metres.
name: parking_lot
seed: 220
extent_m: 110
texture_size_px: 512
ground:
  size_m: [300, 300]
  texture: asphalt
  tile_m: 4
route:
  points: [[0, 0], [63, 0], [63, 18], [0, 18], [0, 36], [63, 36]]
  corner_radius_m: 4
  surface: none
objects:
  # Kerbed islands at the ends of the car rows, with lamp posts.
  - {kind: box, name: island_east, position: [60.5, 9, 0.075], size: [1.6, 9, 0.15], texture: concrete}
  - {kind: box, name: island_west, position: [2.6, 27, 0.075], size: [1.6, 9, 0.15], texture: concrete}
  - {kind: box, name: island_south, position: [60.5, -6, 0.075], size: [1.6, 4.5, 0.15], texture: concrete}
  - {kind: box, name: island_north, position: [2.6, 42, 0.075], size: [1.6, 4.5, 0.15], texture: concrete}
  - {kind: lamp, position: [60.5, 9], height_m: 8, yaw_deg: 90}
  - {kind: lamp, position: [2.6, 27], height_m: 8, yaw_deg: 90}
  - {kind: lamp, position: [30, -9.8], height_m: 8, yaw_deg: 90}
  - {kind: lamp, position: [30, 45.8], height_m: 8, yaw_deg: -90}
  - {kind: tree, position: [60.5, 12], height_m: 5, crown_radius_m: 1.2, trunk_radius_m: 0.1}
  - {kind: tree, position: [2.6, 24], height_m: 5, crown_radius_m: 1.2, trunk_radius_m: 0.1}
  # Perimeter kerbs with grass strips, the shopping centre and a cart shelter.
  - {kind: road, name: kerb_south, points: [[-12, -10.6], [75, -10.6]], width_m: 1.2,
     centre_line: false, edge_lines: false, curbs: true, texture: grass}
  - {kind: road, name: kerb_north, points: [[-12, 46.6], [75, 46.6]], width_m: 1.2,
     centre_line: false, edge_lines: false, curbs: true, texture: grass}
  - {kind: building, name: shopping_centre, position: [30, 75], size: [80, 30, 11], texture: facade}
  - {kind: building, name: pharmacy, position: [100, 20], size: [16, 20, 6], texture: brick}
  - {kind: box, name: cart_shelter, position: [32, 20.2, 1.1], size: [5, 1.2, 2.2], texture: metal}
  # A painted crossing across the first aisle.
  - {kind: marking, points: [[30, -2.5], [30, 2.5]], width_m: 0.4}
  - {kind: marking, points: [[31, -2.5], [31, 2.5]], width_m: 0.4}
  - {kind: marking, points: [[32, -2.5], [32, 2.5]], width_m: 0.4}
generate:
  # Two rows of cars between each pair of aisles and one outside each outer aisle (front to
  # front, some stalls empty), with their stall lines.
  - {layout: row, object: {kind: car, yaw_deg: 90, colour: [0.2, 0.25, 0.5]}, from: [5, 5.5],
     to: [58, 5.5], spacing_m: 2.8, fill: 0.35, jitter_m: 0.12, yaw_jitter_deg: 3}
  - {layout: row, object: {kind: car, yaw_deg: -90, colour: [0.7, 0.7, 0.7]}, from: [5, 12.5],
     to: [58, 12.5], spacing_m: 2.8, fill: 0.35, jitter_m: 0.12, yaw_jitter_deg: 3}
  - {layout: row, object: {kind: car, yaw_deg: 90, colour: [0.55, 0.08, 0.08]}, from: [5.5, 23.5],
     to: [58, 23.5], spacing_m: 2.8, fill: 0.35, jitter_m: 0.12, yaw_jitter_deg: 3}
  - {layout: row, object: {kind: car, yaw_deg: -90, colour: [0.1, 0.1, 0.1]}, from: [5.5, 30.5],
     to: [58, 30.5], spacing_m: 2.8, fill: 0.35, jitter_m: 0.12, yaw_jitter_deg: 3}
  - {layout: row, object: {kind: car, yaw_deg: -90, colour: [0.85, 0.85, 0.85]}, from: [5, -5.5],
     to: [58, -5.5], spacing_m: 2.8, fill: 0.4, jitter_m: 0.12, yaw_jitter_deg: 3}
  - {layout: row, object: {kind: car, yaw_deg: 90, colour: [0.3, 0.4, 0.3]}, from: [5.5, 41.5],
     to: [58, 41.5], spacing_m: 2.8, fill: 0.4, jitter_m: 0.12, yaw_jitter_deg: 3}
  - {layout: row, object: {kind: marking, points: [[0, 3.2], [0, 14.8]]}, from: [3.6, 0],
     to: [59.6, 0], spacing_m: 2.8}
  - {layout: row, object: {kind: marking, points: [[0, 21.2], [0, 32.8]]}, from: [4.1, 0],
     to: [59.6, 0], spacing_m: 2.8}
  - {layout: row, object: {kind: marking, points: [[0, -3.2], [0, -7.8]]}, from: [3.6, 0],
     to: [59.6, 0], spacing_m: 2.8}
  - {layout: row, object: {kind: marking, points: [[0, 39.2], [0, 43.8]]}, from: [4.1, 0],
     to: [59.6, 0], spacing_m: 2.8}
  # Trees around the lot.
  - {layout: scatter, object: {kind: tree, height_m: 9, crown_radius_m: 2.8}, count: 25,
     region: [-40, -40, 110, 58], route_clearance_m: 14, min_spacing_m: 7, scale: [0.7, 1.3]}
