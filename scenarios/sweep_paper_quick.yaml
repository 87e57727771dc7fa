# sweep_paper_quick: a reduced version of sweep_paper_lighting_change.yaml that runs here in a few
# minutes: the first 12 m of the campus loop, 6 of the paper's repeat times (night, pre-dawn, low
# sun, noon, sunset flare, dusk), SIFT.
#   vtrbench sweep scenarios/sweep_paper_quick.yaml --out out/paper_quick --jobs 2
#   vtrbench report out/paper_quick
name: paper_quick
scenario: paper_lighting_change.yaml
repeats:
  datetimes: ["2021-08-09 03:08", "2021-08-09 05:50", "2021-08-03 07:16", "2021-08-03 12:04",
              "2021-08-03 19:57", "2021-08-03 20:51"]
split_repeats: true
grid:
  route.length_m: [12]
