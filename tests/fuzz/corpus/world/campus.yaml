# campus: a ~265 m loop, half on a campus road and half off-road, like the lighting-change path of
# the deep-learned-features VT&R experiments. Coordinates: x east, y north, metres.
#
# South leg (on-road): the east-bound lane of an asphalt road with a dashed centre line, edge lines
# and curbs; parked cars beyond the south curb, buildings behind them, lamp posts along the north
# side. East leg: a dirt track with bushes and tall grass. North leg: a mown grass lane beside a
# chain-link fence, trees and tall buildings beyond it. West leg: a gravel track under a row of
# trees. The lawn inside the loop has trees and bushes.
name: campus
seed: 2021
extent_m: 120
texture_size_px: 512
ground:
  size_m: [400, 400]
  texture: grass
  tile_m: 3
route:
  points: [[0, 0], [92, 0], [92, 45], [0, 45]]
  closed: true
  corner_radius_m: 5
  surface: none
objects:
  # The road along the south leg; curb gaps where the route leaves and joins it.
  - {kind: road, name: main_road, points: [[-30, 1.75], [125, 1.75]], width_m: 7, dashed: true,
     curbs: true, curb_gaps_m: [[25, 38], [114, 127]]}
  - {kind: road, name: parking_strip, points: [[8, -3.6], [84, -3.6]], width_m: 3.4,
     centre_line: false, edge_lines: false, texture: asphalt}
  - {kind: road, name: east_track, points: [[92, 3], [92, 45], [70, 45]], width_m: 2.4,
     corner_radius_m: 5, centre_line: false, edge_lines: false, texture: dirt}
  - {kind: road, name: west_track, points: [[25, 45], [0, 45], [0, 3]], width_m: 2.4,
     corner_radius_m: 5, centre_line: false, edge_lines: false, texture: gravel}
  - {kind: road, name: footpath, points: [[46, 8], [46, 38]], width_m: 1.8, centre_line: false,
     edge_lines: false, texture: concrete}
  # Buildings south of the road and on the northern horizon.
  - {kind: building, name: hall, position: [22, -20], size: [30, 12, 12], texture: facade}
  - {kind: building, name: library, position: [60, -19], size: [24, 10, 9], texture: brick}
  - {kind: building, name: lab, position: [100, -23], size: [20, 14, 15], texture: facade}
  - {kind: building, name: tower, position: [30, 95], size: [22, 18, 28], texture: facade}
  - {kind: building, name: residence, position: [75, 88], size: [36, 12, 16], texture: brick}
  - {kind: building, name: annex, position: [-40, 60], size: [14, 30, 10], yaw_deg: 10,
     texture: concrete}
  - {kind: building, name: garage, position: [130, 30], size: [12, 24, 6], texture: concrete}
  # The chain-link fence north of the grass lane, and a short one at the east end.
  - {kind: fence, name: north_fence, from: [-15, 48.5], to: [105, 48.5], height_m: 2.1}
  - {kind: fence, name: east_fence, from: [105, 48.5], to: [105, 12], height_m: 2.1}
  # Lamp posts along the north side of the road, arms over it.
  - {kind: lamp, position: [12, 6.4], yaw_deg: -90}
  - {kind: lamp, position: [38, 6.4], yaw_deg: -90}
  - {kind: lamp, position: [64, 6.4], yaw_deg: -90}
  - {kind: lamp, position: [108, 6.4], yaw_deg: -90}
  - {kind: lamp, position: [46, 40], yaw_deg: 0, height_m: 4.5}
  # Named landmarks by the off-road legs.
  - {kind: box, name: electrical_box, position: [96, 22, 0.7], size: [1.2, 0.8, 1.4],
     texture: metal}
  - {kind: box, name: bench, position: [50, 42, 0.25], size: [1.8, 0.5, 0.5], texture: bark}
  - {kind: rock, name: boulder, position: [-4, 20], radius_m: 0.9}
  - {kind: pole, name: sign_post, position: [3.5, 30], height_m: 2.5, radius_m: 0.05}
  - {kind: tall_grass, position: [97, 32], radius_m: 2.5, height_m: 0.9}
  - {kind: tall_grass, position: [97, 12], radius_m: 2.2, height_m: 0.8}
generate:
  # Parked cars along the parking strip: some places empty.
  - {layout: row, object: {kind: car, colour: [0.6, 0.1, 0.1]}, from: [12, -3.6], to: [80, -3.6],
     spacing_m: 6.2, fill: 0.5, jitter_m: 0.15, yaw_jitter_deg: 2}
  - {layout: row, object: {kind: car, colour: [0.75, 0.75, 0.78]}, from: [15, -3.6],
     to: [80, -3.6], spacing_m: 12.4, fill: 0.4, jitter_m: 0.15}
  # Trees: a row along the west track, a screen beyond the fence, and scattered on the lawn.
  - {layout: row, object: {kind: tree, height_m: 9, crown_radius_m: 2.8, trunk_radius_m: 0.25},
     from: [-6.5, 6], to: [-6.5, 42], spacing_m: 7, fill: 0.9, jitter_m: 0.6, scale: [0.8, 1.2]}
  - {layout: scatter, object: {kind: tree, height_m: 10, crown_radius_m: 3.2},
     count: 18, region: [-20, 54, 110, 75], route_clearance_m: 8, min_spacing_m: 6,
     scale: [0.7, 1.3]}
  - {layout: scatter, object: {kind: tree, height_m: 8, crown_radius_m: 2.5},
     count: 10, region: [8, 9, 84, 36], route_clearance_m: 6, min_spacing_m: 9, scale: [0.7, 1.2]}
  - {layout: scatter, object: {kind: bush, radius_m: 0.9, height_m: 1.1},
     count: 14, region: [6, 8, 86, 38], route_clearance_m: 3, min_spacing_m: 3, scale: [0.6, 1.4]}
  - {layout: scatter, object: {kind: bush, radius_m: 0.8, height_m: 1.2},
     count: 8, region: [95, 6, 103, 44], route_clearance_m: 2.5, min_spacing_m: 3,
     scale: [0.7, 1.3]}
  - {layout: scatter, object: {kind: tree, height_m: 11, crown_radius_m: 3},
     count: 12, region: [-30, -40, 130, -8], route_clearance_m: 10, min_spacing_m: 8,
     scale: [0.7, 1.2]}
