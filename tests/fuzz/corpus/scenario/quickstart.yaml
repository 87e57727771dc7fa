# quickstart: the README's main job. Teach 60 m of the campus loop (road, then the turn onto the
# dirt track) at noon; repeat it at night, dawn, morning, noon and dusk on the same day.
name: quickstart
world: campus
place: {latitude_deg: 43.7822, longitude_deg: -79.4661, utc_offset_h: -4}
teach: "2021-08-03 12:00"
repeats:
  datetimes: ["2021-08-03 03:00", "2021-08-03 05:50", "2021-08-03 07:16", "2021-08-03 12:00",
              "2021-08-03 20:51"]
route: {from_m: 10, length_m: 60}
features: orb
controller: {type: mpc, max_speed_mps: 0.8}
corridor_m: 1.5
seeds: {teach: 1, repeats: 2}
