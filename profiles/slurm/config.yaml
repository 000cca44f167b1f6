# SLURM clusters, through snakemake-executor-plugin-slurm (pip install snakemake-executor-plugin-slurm):
#   snakemake --profile profiles/slurm
# Every rule declares threads, mem_mb and runtime (minutes); the plugin turns them into
# sbatch --cpus-per-task, --mem and --time. Status checks keep the plugin's defaults (sacct,
# which needs the cluster's accounting database).
executor: slurm
# at most this many jobs queued or running at once
jobs: 50
# submitted jobs run `python -m snakemake` in this working directory: it must be on a file
# system the compute nodes share; wait for outputs written on another node to appear
latency-wait: 60
printshellcmds: true
show-failed-logs: true
# resubmit a failed job once (e.g. a node failure)
retries: 1
default-resources:
  # Without these the plugin uses the cluster's default partition (the one `sinfo` marks with
  # a *) and guesses the account from your recent jobs. Uncomment and set them if your site
  # requires them:
  # slurm_partition: "<partition>"
  # slurm_account: "<account>"
  # rules without their own values (all rules here declare them) get these
  mem_mb: 2000
  runtime: 30
