# Snakemake profile for a Slurm cluster (README, "On a Slurm cluster"):
#
#   snakemake --profile profiles/slurm [--config dataset=data/mylab ...]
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
# Partition and account: edit this profile (or a copy of it: `cp -r profiles/slurm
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
# every rule to them): mem_mb at least 1.5 times the largest max_rss, rounded up to 500 MB, and
# more where a short peak escapes Snakemake's sampling (the simulation's), runtime at least
# three times the longest wall time, in minutes. Every rule is single-threaded, so
# cpus_per_task stays 1. Longer trials or paths need more: edit the numbers here
# (`--set-resources` on the command line replaces this whole map).
set-resources:
  synth: # 482 MB, 47 s: the demo world
    mem_mb: 1500
  demonstrations: # 911 MB, 76 s per series: every stage of its trials' tracking exports
    mem_mb: 2000
  reference_demonstrations: # 788 MB, 96 s per series: the same on the demo world's noise-free poses
    mem_mb: 2000
  evaluate_model: # 545 MB, 169 s per series: leave-one-trial-out, grows with the square of its trials
    mem_mb: 2000
    runtime: 30
  path_motions: # 1206 MB, 66 s per path: its table, its motions and their scores
    mem_mb: 2000
  path_robot: # 867 MB, 89 s per path: plan, simulation (0.9 GB at its peak), recording; grows with the path
    mem_mb: 4000
    runtime: 30
  record_dataset: # 563 MB, 14 s
    mem_mb: 1500

# A cluster without job accounting (no slurmdbd; the one-node cluster of the tests): job states
# from squeue rather than sacct. With accounting, delete `slurm-status-command` to let the
# plugin use sacct. `slurm-no-account` submits without an account (plugin 2.8.0 also goes on
# without one when none is set and none can be guessed); delete it when you set slurm_account.
slurm-status-command: squeue
slurm-no-account: true
