# field: a ~275 m loop over an open, gently rolling field, with sparse landmarks at its edges: tree
# lines, a barn, hay bales, a fence and a power line. Little texture close by except the grass and
# the worn track: a hard case for localization. Coordinates: x east, y north, metres.
name: field
seed: 275
extent_m: 150
texture_size_px: 512
ground:
  size_m: [320, 260]
  texture: grass
  tile_m: 4
  terrain: {amplitude_m: 0.5, wavelength_m: 45, resolution_m: 2.0, octaves: 2}
route:
  points: [[0, 0], [105, 0], [105, 42], [0, 42]]
  closed: true
  corner_radius_m: 10
  surface: dirt
  width_m: 1.8
objects:
  - {kind: building, name: barn, position: [140, 70], size: [18, 12, 9], yaw_deg: 15,
     texture: brick}
  - {kind: building, name: silo, position: [158, 55], size: [5, 5, 14], texture: metal}
  - {kind: building, name: farmhouse, position: [-45, -40], size: [12, 9, 7], texture: facade}
  - {kind: fence, name: south_fence, from: [-30, -25], to: [135, -25], height_m: 1.3}
  - {kind: rock, name: erratic, position: [52, 22], radius_m: 1.4}
generate:
  # Tree lines at the west and east edges, a few scattered trees north.
  - {layout: row, object: {kind: tree, height_m: 12, crown_radius_m: 3.5, trunk_radius_m: 0.3},
     from: [-38, -20], to: [-38, 70], spacing_m: 9, fill: 0.8, jitter_m: 1.5, scale: [0.7, 1.3]}
  - {layout: row, object: {kind: tree, height_m: 10, crown_radius_m: 3},
     from: [148, -20], to: [148, 40], spacing_m: 10, fill: 0.7, jitter_m: 2, scale: [0.7, 1.2]}
  - {layout: scatter, object: {kind: tree, height_m: 9, crown_radius_m: 3}, count: 8,
     region: [-20, 62, 130, 90], route_clearance_m: 15, min_spacing_m: 12, scale: [0.6, 1.3]}
  # Hay bales near the loop's corners, and a power line along the north.
  - {layout: scatter, object: {kind: rock, radius_m: 0.75, texture: dirt}, count: 12,
     region: [-25, -18, 130, 60], route_clearance_m: 6, min_spacing_m: 8, scale: [0.9, 1.1]}
  - {layout: row, object: {kind: pole, height_m: 9, radius_m: 0.14, texture: bark},
     from: [-30, 66], to: [150, 66], spacing_m: 30}
