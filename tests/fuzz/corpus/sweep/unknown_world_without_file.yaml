name: inline
scenario:
  name: s
  world: c;mpus
  teach: "2021-08-03 12:00"
  repeats: {datetimes: ["2021-08-03 12:00", "2021-08-03 22:00"]}
  route: {from_m: 0, length_m: 7}
  expectations:
    repeats:
      - {name: night, select: {from: "21:00", to: "04:00"}, max_failure_rate: 0.05}
    overall: {min_autonomous: 2}
split_repeats: true
grid:
  controller.max_speed_mps: [0.5, 0.8]
  features: [orb, sift]
