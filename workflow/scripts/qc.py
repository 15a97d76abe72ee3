"""Rule qc: a study's QC record (cohort_report.write_qc), run by Snakemake (`snakemake` is the rule's object).  A
script rather than a run: block, measured: the ten-study throughput run was 3-4 s slower with the record written
in Snakemake's own process."""
import sys

sys.path.insert(0, snakemake.scriptdir)
import cohort_report  # noqa: E402

record = cohort_report.write_qc(snakemake.wildcards.study, snakemake.input.detect, snakemake.params.detect_log,
                                snakemake.output[0], snakemake.params.version, snakemake.params.dicom)
with open(snakemake.log[0], "w") as f:
    f.write("qc %s: %d candidates, %d marks\n" % (snakemake.wildcards.study, record["candidates"], record["marks"]))
