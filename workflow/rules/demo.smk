# config cohort=demo: the workflow makes its own studies, randomized phantoms written as DICOM series with their
# truth (polyp-cad phantom --randomize), so that it can be tried with nothing but the package.


rule phantom:
    output:
        # The series (dicom/) and the manifest appear with it: polyp-cad writes the folder whole.
        os.path.join(RESULTS, "demo", "{study}", "truth.json"),
    log:
        os.path.join(RESULTS, "logs", "phantom", "{study}.log"),
    params:
        cad=POLYP_CAD,
        seed=lambda wc: STUDIES[wc.study]["phantom_seed"],
        folder=lambda wc: os.path.join(RESULTS, "demo", wc.study),
        stratum=config["demo_stratum"],
        voxels=config["demo_max_voxels"],
    threads: 1
    resources:
        mem_mb=1024,
        runtime=10,
    shell:
        "{params.cad:q} phantom --randomize --stratum {params.stratum} --seed {params.seed}"
        " --max-voxels {params.voxels} --format dicom --out {params.folder:q} 2> {log:q}"
