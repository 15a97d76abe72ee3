# snakemake --profile workflow/profiles/local --config cohort=SHEET.csv : one machine, all its cores.
cores: all
keep-going: true
rerun-incomplete: true
printshellcmds: true
# detect's own threads are set in the workflow's config (detect.threads); a job gets them when it starts.
