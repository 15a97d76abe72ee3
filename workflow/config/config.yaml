# Settings of the cohort workflow (workflow/schemas/config.schema.yaml says what each may be).  Override any of
# them with --config KEY=VALUE, or give a file of your own with --configfile.

# The cohort sheet (CSV: study_id,dicom[,annotations][,role]; relative paths from the sheet's folder), or "demo":
# randomized phantom studies the workflow makes itself.
cohort: demo
# Where everything is written (relative to Snakemake's working folder).
results: results
# The polyp-cad program; empty: build/bin/polyp-cad beside this workflow when built, else polyp-cad on the PATH.
polyp_cad: ""

# cohort=demo: how many studies, the first phantom seed, the stratum of the randomized family (polyp-cad phantom
# --list-strata; any: drawn from the seed) and its voxel budget in millions (4: small scans that run in seconds;
# 30 for scans of clinical size).
demo_studies: 3
demo_first_seed: 1
demo_stratum: standard
demo_max_voxels: 4

detect:
  threads: 2
  # Memory per detect job (MB): given to the scheduler and to polyp-cad (--max-memory), which refuses a volume
  # that would not fit instead of being killed.  A 512 x 512 x 300 series needs about 2 GB.
  mem_mb: 4096
  # Time limit of a detect job for a scheduler (minutes).
  runtime_min: 30
  # DICOM structured reports of the marks (colon-cad-sr.dcm, measurement-report.dcm) beside them.
  sr: true
  # Renderings of the marks: none, marks or all.
  render: none
  # A scoring model (JSON) in place of the built-in one; empty: built in.
  model: ""
  # More detect options, as on its command line (for example "--operating-point fp=2").
  extra: ""

study:
  # More study options (for example "--cross-validate").
  options: ""

train:
  # Options of the training study on the rows marked train (polyp-cad study --train-model).
  options: "--cross-validate"
