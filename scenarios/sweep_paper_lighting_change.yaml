# sweep_paper_lighting_change: the paper's closed-loop lighting-change study as a sweep: the whole
# campus loop taught on 2021-08-02 at 12:14, repeated at the 40 times of
# paper_lighting_change.yaml (03:08 to 22:18 on 2021-08-03 and 2021-08-09), SIFT, 0.8 m/s.
# split_repeats: every repeat time is a run of its own, so the 40 repeats spread over --jobs and
# over shards on a cluster (tools/slurm/submit_sweep.sh); the runs share one teach (the first
# teaches it into out/.../teaches/, the others load it). About 6 simulated minutes of teach and
# 40 x 6 of repeats; on this 2-core machine that is a night, on a cluster an hour.
#   vtrbench sweep scenarios/sweep_paper_lighting_change.yaml --out out/paper --jobs 2
#   vtrbench report out/paper
name: paper_lighting_change
scenario: paper_lighting_change.yaml
split_repeats: true
