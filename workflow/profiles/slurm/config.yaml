# Snakemake profile for a Slurm cluster (README, "On a Slurm cluster"):
#
#   snakemake --profile workflow/profiles/slurm [--config dataset=data/mylab ...]
#
# Every job is submitted with sbatch by snakemake-executor-plugin-slurm (a dependency of
# prosip). The jobs run `prosip <verb>` from the project's .venv, which therefore must be on a
# file system the compute nodes share, as must the project folder; Snakemake itself runs on the
# login node and only waits for the jobs.

executor: slurm
jobs: 100 # jobs queued or running at a time
latency-wait: 60 # seconds an output may take to show up on the shared file system

# Every job's request unless set-resources says otherwise: one core, 1000 MB, 10 minutes.
#
# Partition and account: edit this profile (or a copy of it: `cp -r workflow/profiles/slurm
# ~/mylab-slurm`, then `--profile ~/mylab-slurm`): set `slurm_partition` to your cluster's
# partition (`sinfo -s` lists them) and add `slurm_account: <account>` below it (`sacctmgr show
# associations user=$USER format=account` lists yours). On the command line,
# `--default-resources` replaces this whole list, so give all of it:
#   --default-resources slurm_partition=<partition> slurm_account=<account> mem_mb=1000 runtime=10 cpus_per_task=1
default-resources:
  slurm_partition: main
  mem_mb: 1000
  runtime: 10 # minutes
  cpus_per_task: 1

# Per rule, from the `benchmark:` files of finished demo-world runs on a 2-core machine (45
# trials, 10 paths; measured.tsv beside this file has the maxima and tests/test_slurm.py holds
# every rule to them): mem_mb at least twice the largest max_rss, rounded up to 500 MB, runtime
# at least three times the longest wall time, in minutes. Every rule is single-threaded
# (cpu_time <= s in every benchmark), so cpus_per_task stays 1. Longer trials or paths need more:
# edit the numbers here (`--set-resources` on the command line replaces this whole map).
set-resources:
  synth: # 594 MB, 23 s: the demo world
    mem_mb: 1500
  segment: # 610 MB, 31 s per trial
    mem_mb: 1500
  project: # 817 MB, 34 s per trial
    mem_mb: 2000
  annotate: # 875 MB, 47 s per path
    mem_mb: 2000
  predict_kernel: # 679 MB, 12 s per path
    mem_mb: 1500
  evaluate: # 739 MB, 30 s per path
    mem_mb: 1500
  evaluate_model: # 748 MB, 695 s: leave-one-trial-out, grows with the square of the trials
    mem_mb: 2000
    runtime: 60
  simulate: # 3679 MB, 202 s per path; grows with the path's length
    mem_mb: 8000
    runtime: 30
  record_dataset: # 537 MB, 21 s
    mem_mb: 1500
  record_path: # 516 MB, 23 s per path
    mem_mb: 1500

# A cluster without job accounting (no slurmdbd; the one-node cluster of the tests): job states
# from squeue rather than sacct. With accounting, delete `slurm-status-command` to let the
# plugin use sacct. `slurm-no-account` submits without an account (plugin 2.8.0 also goes on
# without one when none is set and none can be guessed); delete it when you set slurm_account.
slurm-status-command: squeue
slurm-no-account: true
