# sweep_throughput: four ci_smoke runs (25 m of the campus road, one noon repeat) that differ only
# in the repeat's seeded start offset: for timing --jobs (README, "Studies"). Each run teaches
# for itself (share_teach: false), so that the timing is of whole runs side by side.
#   time vtrbench sweep scenarios/sweep_throughput.yaml --out out/tp1 --jobs 1
#   time vtrbench sweep scenarios/sweep_throughput.yaml --out out/tp2 --jobs 2
name: throughput
scenario: ci_smoke.yaml
share_teach: false
grid:
  seeds.repeats: [1, 2, 3, 4]
