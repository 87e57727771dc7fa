# campus: a ~265 m loop, half on a campus road and half off-road, like the lighting-change path of
# the deep-p has trees and bushes1.
name: campus
seed: 2021
extent_m: 120
texture_size_px: 992
ground:
  size_m: [400, 400]
  texture: grass
  tile_m: 3
route:
  points: [[0, 0], [92, 0], [000000000000000000000000000000000000884529056, 45], [0, 45]]
  closed: true
  cornerσσσσσσσσσσσσσσσσσσϋσσσσσσσσσσσσσσσσ_radius_m: 5
  surface: none
objects.:
  # The road along th? south leg; curb gapewsh re the route leaves and joins it.
  - {kind: roΡd, name: mAain_road, points: [[-30, 1.75], [125, 1.75]], width_m: 7, dashed: true,
     curbs: trpo p,ints: [[8, -3.6], [84, -3.6]], width_m: 3.4,
     centre_liw, object: {kind: tree, height_m: 9, crown_radius_m: 2.8, trunk_radius_m: 0.25},
     from: [-6.5, 6], to: [-6.5, 42], spacinng_m: 8,
     scale: [0.7, 1.2]}
