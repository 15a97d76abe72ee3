# The cohort stage: the studies with annotations gathered into cohort folders (links to their series, their
# annotations and their detect results), polyp-cad study on the test rows, a model trained on the train rows
# when there are any, and the cohort report.


rule train_model:
    input:
        **cohort_inputs(TRAINING),
    output:
        model=os.path.join(RESULTS, "model.json"),
        study=directory(os.path.join(RESULTS, "training-study")),
    log:
        os.path.join(RESULTS, "logs", "train_model.log"),
    params:
        cad=POLYP_CAD,
        cohort=os.path.join(RESULTS, "cohort", "train"),
        studies=TRAINING,
        options=config["train"]["options"],
    threads: config["detect"]["threads"]
    resources:
        mem_mb=config["detect"]["mem_mb"],
        runtime=config["detect"]["runtime_min"],
    run:
        cohort_report.make_cohort_folder(params.cohort, params.studies, STUDIES, RESULTS)
        shell(
            "{params.cad:q} study --cohort {params.cohort:q} --out {output.study:q} --train-model {output.model:q}"
            " --threads {threads} --max-memory {resources.mem_mb}M {params.options} --quiet 2> {log:q}"
        )


rule study:
    input:
        unpack(lambda wc: dict(cohort_inputs(EVALUATED), **({"model": study_model()} if TRAINING else {}))),
    output:
        directory(os.path.join(RESULTS, "study")),
    log:
        os.path.join(RESULTS, "logs", "study.log"),
    params:
        cad=POLYP_CAD,
        cohort=os.path.join(RESULTS, "cohort", "test"),
        studies=EVALUATED,
        model=("--model " + study_model()) if study_model() else "",
        options=config["study"]["options"],
    threads: config["detect"]["threads"]
    resources:
        mem_mb=config["detect"]["mem_mb"],
        runtime=config["detect"]["runtime_min"],
    run:
        cohort_report.make_cohort_folder(params.cohort, params.studies, STUDIES, RESULTS)
        shell(
            "{params.cad:q} study --cohort {params.cohort:q} --out {output:q} {params.model} --threads {threads}"
            " --max-memory {resources.mem_mb}M {params.options} --quiet > {log:q} 2>&1"
        )


rule report:
    input:
        qc=[os.path.join(RESULTS, "studies", s, "qc.json") for s in STUDIES],
        study=[os.path.join(RESULTS, "study")] if EVALUATED else [],
        model=[os.path.join(RESULTS, "model.json")] if TRAINING else [],
    output:
        md=REPORT_MD,
        csv=os.path.join(RESULTS, "cohort-report.csv"),
    log:
        os.path.join(RESULTS, "logs", "report.log"),
    threads: 1
    resources:
        mem_mb=256,
        runtime=5,
    run:
        write_cohort_report(final=True)
