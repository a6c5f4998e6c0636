# Workflow profile for a SLURM cluster (snakemake-executor-plugin-slurm >= 2.8). From a login
# node, in the environment where the project is installed (jobs inherit it):
#
#   SBATCH_PARTITION=compute SBATCH_ACCOUNT=myproject \
#       snakemake --workflow-profile workflow/profiles/slurm
#
# It replaces profiles/default, so the default profile's settings are repeated here.
# docs/workflow.md, "Running on a cluster", explains each choice; tests/integration/test_slurm.py runs this
# file against a real one-node cluster (workflow/scripts/local-slurm.sh).
executor: slurm
jobs: 200                     # jobs queued or running at once: every run of the default config in one go
rerun-incomplete: true        # a job killed mid-way (time limit, preemption) is run again, not trusted
keep-going: true              # one failed run does not stop the others
printshellcmds: false
show-failed-logs: true
latency-wait: 60              # s; a network file system may show a node's output late on the login node

# Job status from squeue, not sacct: without an accounting daemon (slurmdbd) every sacct call
# fails and the plugin then waits forever. squeue sees finished jobs for MinJobAge (default
# 300 s), far longer than the status interval. On a cluster with accounting, sacct also works:
# --slurm-status-command sacct.
slurm-status-command: squeue
slurm-init-seconds-before-status-checks: 5   # first check after 5 s (default 40), then +10 s while nothing ends

# The runs go to SLURM as job arrays: one sbatch call per batch of ready runs, not one per run.
slurm-array-jobs: simulate,simulate_batch,simulate_wake

# netCDF4/HDF5 file locking fails or hangs on many network file systems (NFS, Lustre); the
# project writes each file once, atomically, so locks are not needed. Set in every job.
precommand: "export HDF5_USE_FILE_LOCKING=FALSE"

# Resources. The simulate rules set their own (workflow/rules/simulate.smk): runtime from the
# run's time steps (t_end / dt, dt = dt_factor c / (n_chord U)) times the measured seconds per
# step, x3, + 5 min; mem_mb 1000 (measured peak RSS 271 MB for any t_end: the wake is capped at
# wake.max_rows, the time history is 80 B per step). The defaults below are for every other rule
# (aggregates, figures, tables): they read run files one at a time; measured on the quick config,
# peak RSS 274-291 MB and ~12 us of CPU per time sample of a run, i.e. < 1 min for the default
# config's largest aggregate (~100 runs x <= 14,000 samples). 1000 MB and 15 min leave > 3x and
# > 15x of room (slow shared file systems, busy nodes).
default-resources:
  # partition and account from the environment (sbatch's own variable names); unset: the
  # cluster's default partition, and the account the plugin finds in sacct (or none).
  slurm_partition: "__import__('os').environ.get('SBATCH_PARTITION', '')"
  slurm_account: "__import__('os').environ.get('SBATCH_ACCOUNT', '')"
  mem_mb: 1000
  runtime: 15
