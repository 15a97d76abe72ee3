# Per study: polyp-cad detect (marks, candidates, lines of curvature, summary.json; the DICOM structured reports
# with detect.sr) and a QC record.  A study that fails leaves no output: the next run, or --rerun-incomplete
# after an interruption, tries it again, and the others are not held up (--keep-going).


rule detect:
    input:
        detect_input,
    output:
        directory(os.path.join(RESULTS, "studies", "{study}", "detect")),
    log:
        os.path.join(RESULTS, "logs", "detect", "{study}.log"),
    params:
        cad=POLYP_CAD,
        dicom=lambda wc: STUDIES[wc.study]["dicom"],
        sr="--sr" if config["detect"]["sr"] else "",
        render=config["detect"]["render"],
        model=("--model " + os.path.abspath(config["detect"]["model"])) if config["detect"]["model"] else "",
        extra=config["detect"]["extra"],
    threads: config["detect"]["threads"]
    resources:
        # The memory budget polyp-cad keeps to (it refuses a volume that would not fit, rather than being killed).
        mem_mb=config["detect"]["mem_mb"],
        runtime=config["detect"]["runtime_min"],
    shell:
        "{params.cad:q} detect --dicom {params.dicom:q} --out {output:q} --threads {threads}"
        " --max-memory {resources.mem_mb}M --render {params.render} {params.sr} {params.model} {params.extra}"
        " --quiet 2> {log:q}"


rule qc:
    input:
        detect=os.path.join(RESULTS, "studies", "{study}", "detect"),
    output:
        os.path.join(RESULTS, "studies", "{study}", "qc.json"),
    log:
        os.path.join(RESULTS, "logs", "qc", "{study}.log"),
    params:
        detect_log=os.path.join(RESULTS, "logs", "detect", "{study}.log"),
        version=VERSION,
        dicom=lambda wc: STUDIES[wc.study]["dicom"],
    threads: 1
    resources:
        mem_mb=256,
        runtime=5,
    script:
        "../scripts/qc.py"
