# paper_published_weights: the paper's own network in the closed loop. The lighting-change
# experiment's teach (campus loop, 2021-08-02 12:14, UTIAS) repeated at seven of its repeat times
# from 03:08 to 22:18, with learned features for VO, the map and localization from the published
# weights the paper used there (network_inthedark_layer32.pth, first layer 32). The weights are not
# part of vtrbench: get them with the paper's download_networks.sh (README, "Bring your own
# network") and set `model` to where they are, relative to this file (here: networks/ in the
# repository's root).
name: paper_published_weights
world: campus
place: {latitude_deg: 43.7822, longitude_deg: -79.4661, utc_offset_h: -4}
teach: "2021-08-02 12:14"
repeats:
  datetimes: ["2021-08-09 03:08", "2021-08-09 05:50", "2021-08-03 07:16", "2021-08-03 12:04",
              "2021-08-03 16:00", "2021-08-03 19:57", "2021-08-03 22:18"]
features: learned
model: ../networks/network_inthedark_layer32.pth
controller: {type: mpc, max_speed_mps: 0.8}
teach_speed_mps: 0.8
corridor_m: 1.5
images_per_repeat: 4
