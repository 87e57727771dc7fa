# sweep_load: 40 ci_smoke runs (25 m of the campus road, one noon repeat) that differ only in the
# repeat's seeded start offset, sharing one teach: the load check of the sweep runner (each run's
# peak RSS from wait4, in runs/<id>/attempts.log). README.md here has the command and results.
name: sweep_load
scenario: ../../ci_smoke.yaml
grid:
  seeds.repeats: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31, 32, 33, 34, 35, 36, 37, 38, 39, 40]
