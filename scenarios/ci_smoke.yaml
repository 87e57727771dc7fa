# ci_smoke: the shortest useful closed loop, for tests: teach 25 m of the campus road at noon,
# repeat it once at noon.
name: ci_smoke
world: campus
place: {latitude_deg: 43.7822, longitude_deg: -79.4661, utc_offset_h: -4}
teach: "2021-08-03 12:00"
repeats:
  datetimes: ["2021-08-03 12:00"]
route: {from_m: 0, length_m: 25}
features: orb
controller: {type: mpc, max_speed_mps: 0.8}
images_per_repeat: 2
# What CI holds it to (`vtrbench run` exits 3 when a bound fails) and the tolerances of `vtrbench
# diff` against a baseline. Measured on main with the HDR renderer (`vtrbench run
# scenarios/ci_smoke.yaml --out DIR`): RMSE 0.017 m, at most 0.081 m off, 0 of 78 localizations
# failed, 0 m on VO, 436 median inliers (MuJoCo's renderer: 0.019 m, 0.081 m, 0 of 78, 394). The
# bounds leave room above that (RMSE 76%, a failure rate of 5% where none failed); re-record them
# when the renderer or the default features change.
expectations:
  repeats:
    - name: every repeat
      autonomous: true
      max_rmse_m: 0.03
      max_error_m: 0.15
      max_failure_rate: 0.05
      max_vo_distance_during_failures_m: 2
      min_median_inliers: 200
  overall:
    min_autonomous: 1
  regression:
    rmse_m: {abs: 0.005}
    max_error_m: {abs: 0.02}
    failure_rate: {abs: 0.02}
    vo_distance_during_failures_m: {abs: 1}
    median_inliers: {rel: 0.1}
