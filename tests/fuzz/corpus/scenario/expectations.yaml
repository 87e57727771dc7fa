name: gate
world: proving_ground
teach: "2021-08-03 12:00"
repeats: {date: "2021-08-03", from: "03:00", to: "22:00", step_min: 120}
route: {from_m: 2, length_m: 10}
features: sift
localization_features: orb
controller: {type: geometric, max_speed_mps: 0.6, lateral_gain: 1.1}
lighting: {headlights: on, fog_density_per_m: 0.02}
camera: {effects: false, noise_seed: 7}
seeds: {teach: 3, repeats: 4}
prior_check: {max_correction_m: 0.5, guided_vo_m: 2}
expectations:
  repeats:
    - name: every repeat
      autonomous: true
      max_rmse_m: 0.05
      min_median_inliers: 30
    - {name: noon, select: {labels: ["12:00"]}, max_wall_s: 300}
  overall: {max_mean_rmse_m: 0.04, max_failure_rate: 0.01, min_autonomous: 9}
  regression:
    rmse_m: {abs: 0.005}
    median_inliers: {rel: 0.1}
