$schema: "http://json-schema.org/draft-07/schema#"
description: >
  One row of a cohort sheet (CSV, one row per study; '#' lines and blank lines are skipped).  Relative paths are
  taken from the sheet's folder.
type: object
properties:
  study_id:
    type: string
    description: the study's name in every output; letters, digits, '.', '_' and '-'
    pattern: "^[A-Za-z0-9][A-Za-z0-9._-]*$"
  dicom:
    type: string
    description: the folder of the study's CT series (one series; of several, the CT series with most slices)
    minLength: 1
  annotations:
    type: string
    description: >
      the polyps seen on the series: annotations.csv or annotations.json as polyp-cad study reads them (README,
      "The annotation file"), or a phantom's truth.json; a study without one is detected and checked only
    pattern: "(\\.csv|\\.json)$"
  role:
    type: string
    description: train (the model is trained on it) or test (evaluated; the default)
    enum: [train, test]
required: [study_id, dicom]
