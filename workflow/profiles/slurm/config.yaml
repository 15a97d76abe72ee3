# snakemake --profile workflow/profiles/slurm --config cohort=SHEET.csv : every job a Slurm job (Snakemake's
# built-in Slurm executor, Snakemake 7.19 or later), submitted from a login node.  Set the account and partition
# of your site below (or with --default-resources); a job's memory, threads and time limit are the rule's
# resources (detect: detect.mem_mb, detect.threads, detect.runtime_min of the workflow's config).
slurm: true
jobs: 100
keep-going: true
rerun-incomplete: true
latency-wait: 60
printshellcmds: true
default-resources:
  - slurm_account=ctc
  - slurm_partition=batch
  - mem_mb=1024
  - runtime=30
