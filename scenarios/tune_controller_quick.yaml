# tune_controller_quick: a small version of tune_controller.yaml that runs in a few minutes here:
# 12 m of the campus road, two lighting conditions, 2 x 2 settings (4 runs).
#   vtrbench sweep scenarios/tune_controller_quick.yaml --out out/tune_quick --jobs 2
#   vtrbench report out/tune_quick
name: tune_controller_quick
scenario: ci_smoke.yaml
repeats:
  datetimes: ["2021-08-03 07:16", "2021-08-03 12:00"]
grid:
  route.length_m: [12]
  controller.max_speed_mps: [0.6, 1.2]
  controller.lateral_weight: [5, 40]
