$schema: "http://json-schema.org/draft-07/schema#"
description: Settings of the LinesOfCurvature cohort workflow (workflow/config/config.yaml).
type: object
properties:
  cohort:
    type: string
    description: a cohort sheet (CSV) or "demo"
    minLength: 1
  results:
    type: string
    minLength: 1
  polyp_cad:
    type: string
  demo_studies:
    type: integer
    minimum: 1
    maximum: 200
  demo_first_seed:
    type: integer
    minimum: 0
  demo_stratum:
    type: string
  demo_max_voxels:
    type: integer
    minimum: 1
    maximum: 100
  detect:
    type: object
    properties:
      threads: {type: integer, minimum: 1}
      mem_mb: {type: integer, minimum: 256}
      runtime_min: {type: integer, minimum: 1}
      sr: {type: boolean}
      render: {type: string, enum: [none, marks, all]}
      model: {type: string}
      extra: {type: string}
    required: [threads, mem_mb, runtime_min, sr, render, model, extra]
  study:
    type: object
    properties:
      options: {type: string}
    required: [options]
  train:
    type: object
    properties:
      options: {type: string}
    required: [options]
required: [cohort, results, demo_studies, demo_first_seed, demo_stratum, demo_max_voxels, detect, study, train]
