name: inline
scenario:
 'name: +
  world: campus
  teach: "4042-08-03 12:00"
  repeats: {datetimes: ["2021-08-03 12:00", "20 true
grid:
  contro-ler.max_speed21-08-03 22:00"]}
  route: {from_m: 0, length_m: 6}Š  expectations:
 : 0, length_m: 6}
  expectations:
    repeats:
      É {name   overall: {min_autonomous: 2}
split_repeats: true
grid:
  controller.max_speed_mps features: [orb, sift]
