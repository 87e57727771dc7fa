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
