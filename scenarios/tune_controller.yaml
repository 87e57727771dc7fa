# tune_controller: the MPC path tracker's speed cap and lateral-error weight on the 25 m campus road
# of ci_smoke.yaml, each setting taught at noon and repeated under three lighting conditions (low
# morning sun, noon, dusk): 3 x 3 settings = 9 runs of one teach and 3 repeats (estimated at
# half an hour here with --jobs 2; not run in full). The report's "Controller tuning" section
# tables and plots mean RMSE and max error against the parameters and names the best setting
# (lowest mean RMSE with every repeat autonomous):
#   vtrbench sweep scenarios/tune_controller.yaml --out out/tune --jobs 2 && vtrbench report out/tune
name: tune_controller
scenario: ci_smoke.yaml
repeats:
  datetimes: ["2021-08-03 07:16", "2021-08-03 12:00", "2021-08-03 20:51"]
grid:
  controller.max_speed_mps: [0.5, 0.8, 1.2]
  controller.lateral_weight: [5, 20, 80]
