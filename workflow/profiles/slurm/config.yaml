# SLURM profile (needs `pip install -e '.[slurm]'`, i.e. snakemake-executor-plugin-slurm 2.8.0):
#   snakemake --workflow-profile workflow/profiles/slurm --configfile config/config.yaml
# Run it on the login/head node; every job is one sbatch submission (or one per group, below).
# Site settings (partition, account, QoS) belong in a global --profile or on the command line:
#   --default-resources slurm_partition=NAME slurm_account=NAME   (or drop slurm-no-account)
executor: slurm
# Jobs queued or running at once (SLURM jobs, i.e. groups count once).
jobs: 50
# With a cluster executor this is not a limit on the whole run but the most CPUs one submitted
# job may ask for. It matters for group jobs (below): their jobs are packed into layers of at
# most this many threads, so a group asks for 2 CPUs and runs its jobs two at a time. Raise it
# to the node size to run more of a group side by side.
cores: 2
# Shared file systems (NFS, Lustre) show a job's outputs on the head node with a delay.
latency-wait: 60
rerun-triggers: [mtime, params, input, code, software-env]
rerun-incomplete: true
keep-going: false
printshellcmds: true
show-failed-logs: true
# Bounded submission and status-query rates keep the controller responsive on a shared cluster.
max-jobs-per-second: 10
max-status-checks-per-second: 1

# Clusters without slurmdbd (AccountingStorageType=accounting_storage/none) cannot answer
# sacct, so poll squeue. squeue only lists a finished job for MinJobAge seconds (default 300),
# and the plugin requires MinJobAge >= 3 x the first status-check delay, hence 10 s here
# (the plugin's default of 40 s also delays every short job by up to 40 s).
slurm-status-command: squeue
slurm-init-seconds-before-status-checks: 10
# Without accounting there are no accounts to guess or validate (sacctmgr/sshare fail).
slurm-no-account: true

default-resources:
  # minutes (sbatch -t)
  runtime: 30
  # MiB per job (sbatch --mem)
  mem_mb: 1000
  # A rule's threads become its CPUs, so a 2-thread rule gets 2 CPUs (sbatch --cpus-per-task).
  cpus_per_task: threads

# Every rule declares its own resources (measured peaks: process 216-226 MiB, record 251 MiB,
# aggregate 194 MiB for 2 participants, cohort generation below 1 GB); restating them here would
# silently override a later change in a rule, so there is no set-resources block.

# The per-participant jobs are in group "trials"; each job without a dependency on another
# one of the group is its own connected component. Bundling 5 components per SLURM job cuts
# submissions (and queue waits) five-fold for a cohort. A group job's request is computed by
# Snakemake: its jobs are packed into layers of at most `cores` threads; CPUs and mem_mb are
# summed within a layer and the widest layer counts, runtime is summed over the layers
# (5 one-thread jobs of 2000 MB / 20 min with cores 2: 2 CPUs, 4000 MB, 60 min).
group-components:
  - trials=5
