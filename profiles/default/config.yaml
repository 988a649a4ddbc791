# The workflow's own Snakemake settings, for every run: Snakemake reads profiles/default beside
# the Snakefile by itself (`--workflow-profile none` leaves it out); a --profile (the Slurm one)
# adds to it.
#
# Every job asks for one core, so the greedy scheduler starts the same jobs as the ILP one
# without solving an integer program each time a job ends (the ILP one cost the Snakemake
# process a fifth of a core through a demo-world run).
scheduler: greedy
