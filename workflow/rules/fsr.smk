# Feasible stability regions: one job per condition (parallel on a cluster), then one combine job.
# Solutions are cached in results/fsr/: later stages read the CSVs and never recompute them.
FSR_CONDITIONS = ["S", "S_left", "S_right", "Pmid", "Ppeak"]


wildcard_constraints:
    condition="|".join(FSR_CONDITIONS),


localrules:
    fsr_model,


rule fsr_model:
    input:
        model=config["fsr"]["model"],
    output:
        f"{RESULTS}/fsr/ocp_model.resolved.yaml",
    conda:
        "../envs/stabmargin.yaml"
    log:
        f"{LOGS}/fsr/ocp_model.log",
    params:
        overrides=config["fsr"]["overrides"],
    script:
        "../scripts/write_ocp_model.py"


rule fsr_solve:
    input:
        model=rules.fsr_model.output[0],
    output:
        batch=f"{RESULTS}/fsr/batches/{{condition}}.csv",
        solutions=directory(f"{RESULTS}/fsr/solutions/{{condition}}"),
    conda:
        "../envs/stabmargin.yaml"
    log:
        f"{LOGS}/fsr/batches/{{condition}}.log",
    threads: 1
    resources:
        mem_mb=3000,
        runtime=60,
    # Exit status 3 means some points failed: they are recorded as failed in the CSV (and left out
    # of the spline by fsr_combine), which is a result, not a crash.
    shell:
        "python -m stabmargin fsr solve --config {input.model} --condition {wildcards.condition} "
        "--out {output.batch} --solutions-dir {output.solutions} > {log} 2>&1 || [ $? -eq 3 ]"


rule fsr_combine:
    input:
        model=rules.fsr_model.output[0],
        batches=expand(f"{RESULTS}/fsr/batches/{{condition}}.csv", condition=FSR_CONDITIONS),
    output:
        points=report(f"{RESULTS}/fsr/fsr_points.csv", caption="../report/fsr_points.rst", category="Study 2"),
        continuous=f"{RESULTS}/fsr/fsr_continuous.csv",
    conda:
        "../envs/stabmargin.yaml"
    log:
        f"{LOGS}/fsr/combine.log",
    params:
        out_dir=lambda wc, output: Path(output.points).parent,
    shell:
        "python -m stabmargin fsr combine --config {input.model} --out-dir {params.out_dir} "
        "{input.batches} > {log} 2>&1"


rule fsr_record:
    input:
        model=rules.fsr_model.output[0],
        continuous=rules.fsr_combine.output.continuous,
        solutions=expand(f"{RESULTS}/fsr/solutions/{{condition}}", condition=FSR_CONDITIONS),
    output:
        f"{REPORTS}/recordings/fsr/index.json",
    conda:
        "../envs/stabmargin.yaml"
    log:
        f"{LOGS}/fsr/record.log",
    params:
        out_dir=lambda wc, output: Path(output[0]).parent,
    shell:
        "python -m stabmargin fsr record --config {input.model} --continuous {input.continuous} "
        "--out-dir {params.out_dir} {input.solutions} > {log} 2>&1"
