# offroad: a ~430 m loop on a dirt track over undulating terrain (a heightfield), through woods,
# bushes, boulders and patches of tall grass. Coordinates: x east, y north, metres.
name: offroad
seed: 760
extent_m: 120
texture_size_px: 512
ground:
  size_m: [240, 200]
  texture: grass
  tile_m: 3
  terrain: {amplitude_m: 1.6, wavelength_m: 40, resolution_m: 2.0, octaves: 3}
route:
  points: [[0, 0], [40, -12], [80, -4], [105, 22], [98, 58], [62, 72], [22, 60], [-15, 70],
           [-48, 48], [-42, 12]]
  closed: true
  corner_radius_m: 12
  surface: dirt
  width_m: 2.0
objects:
  - {kind: building, name: cabin, position: [30, 25], size: [7, 5, 4], yaw_deg: 20, texture: bark}
  - {kind: fence, name: paddock, from: [60, 15], to: [80, 35], height_m: 1.4}
  - {kind: rock, name: big_boulder, position: [60, -14], radius_m: 2.0}
generate:
  # Woods: trees everywhere off the track, denser to the north.
  - {layout: scatter, object: {kind: tree, height_m: 10, crown_radius_m: 3, trunk_radius_m: 0.25},
     count: 70, region: [-90, -60, 140, 100], route_clearance_m: 6, min_spacing_m: 6,
     scale: [0.6, 1.4]}
  - {layout: scatter, object: {kind: tree, height_m: 14, crown_radius_m: 3.5}, count: 30,
     region: [-70, 75, 120, 100], route_clearance_m: 8, min_spacing_m: 7, scale: [0.7, 1.2]}
  - {layout: scatter, object: {kind: bush, radius_m: 0.9, height_m: 1.2}, count: 45,
     region: [-70, -40, 125, 90], route_clearance_m: 2.6, min_spacing_m: 3, scale: [0.6, 1.5]}
  - {layout: scatter, object: {kind: rock, radius_m: 0.7}, count: 30,
     region: [-70, -40, 125, 90], route_clearance_m: 2.6, min_spacing_m: 4, scale: [0.5, 1.8]}
  - {layout: scatter, object: {kind: tall_grass, radius_m: 2.5, height_m: 0.9,
     density_per_m2: 5}, count: 30, region: [-70, -40, 125, 90], route_clearance_m: 3.6,
     min_spacing_m: 5, scale: [0.7, 1.3]}
