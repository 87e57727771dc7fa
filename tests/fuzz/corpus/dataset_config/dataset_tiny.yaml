# A tiny dataset for the tests: 5 vertices of train_yard at noon and at night (10 frames).
name: tiny
worlds:
  - {world: train_yard, route: {from_m: 10, length_m: 4}}
conditions:
  - {datetime: "2021-08-03 12:00"}
  - {datetime: "2021-08-03 23:00", headlights: "on"}
vertex_spacing_m: 1.0
pairs: {train: 40, validation: 10, max_vertex_offset: 1}
validation: {block_m: 2.5, every: 2, guard_m: 0}
seed: 7
