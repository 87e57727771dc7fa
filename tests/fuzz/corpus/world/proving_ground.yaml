# proving_ground: a small test world. A grass field with a gravel track (the route to teach), and
# objects at known places: a brick shed, a concrete wall, poles, trees, a fence and marker spheres.
# Coordinates: x east, y north, metres; the route starts at the origin heading east.
name: proving_ground
seed: 11
extent_m: 60
texture_size_px: 512
ground:
  size_m: [160, 160]
  texture: grass
  tile_m: 3
route:
  points: [[0, 0], [30, 0], [38, 3], [44, 9], [47, 17], [47, 30], [44, 38], [38, 44], [30, 47],
           [10, 47], [2, 44], [-4, 38], [-7, 30], [-7, 10], [-5, 4], [0, 0.5]]
  corner_radius_m: 4
objects:
  - {kind: box, name: shed, position: [14, 8, 1.6], size: [6, 4, 3.2], yaw_deg: 0, texture: brick}
  - {kind: box, name: wall, position: [22, -6, 1.0], size: [12, 0.4, 2.0], texture: concrete}
  - {kind: box, name: crate, position: [40, -4, 0.6], size: [1.2, 1.2, 1.2], yaw_deg: 30, texture: bark}
  - {kind: box, name: block_north, position: [24, 54, 2.5], size: [16, 5, 5], texture: brick}
  - {kind: box, name: slab, position: [55, 25, 1.5], size: [3, 10, 3], texture: concrete}
  - {kind: pole, name: pole_a, position: [8, -3], height_m: 5, radius_m: 0.08}
  - {kind: pole, name: pole_b, position: [20, 3.5], height_m: 5, radius_m: 0.08}
  - {kind: pole, name: pole_c, position: [50, 10], height_m: 6, radius_m: 0.1}
  - {kind: tree, name: oak_a, position: [34, 12], height_m: 8, crown_radius_m: 2.5}
  - {kind: tree, name: oak_b, position: [-14, 20], height_m: 9, crown_radius_m: 3}
  - {kind: tree, name: oak_c, position: [12, 38], height_m: 7, crown_radius_m: 2.2}
  - {kind: tree, name: birch, position: [52, 40], height_m: 10, trunk_radius_m: 0.15, crown_radius_m: 2}
  - {kind: fence, name: fence_south, from: [-10, -9], to: [45, -9], height_m: 1.8}
  - {kind: sphere, name: marker_a, position: [6, 2.5, 0.5], radius_m: 0.5, texture: concrete}
  - {kind: sphere, name: marker_b, position: [-2, 24, 0.6], radius_m: 0.6, texture: gravel}
