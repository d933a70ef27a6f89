# Study 1's per-trial chain, batched per participant so Snakemake's per-job overhead stays small.


# Tiny jobs run on the submitting node: a cluster job costs more than they do.
localrules:
    aggregate_study1,


rule process_participant:
    input:
        sheets(),
        participant_c3d,
        **definitions(),
        cfg=f"{RESULTS}/config/process.yaml",
    output:
        multiext(f"{RESULTS}/study1/participants/{{participant}}/", "timeseries.parquet",
                 "outcomes.parquet", "qc.parquet", "gaps.parquet", "quiet.parquet",
                 "points.parquet", "forceplates.parquet"),
    conda:
        "../envs/stabmargin.yaml"
    log:
        f"{LOGS}/study1/participants/{{participant}}.log",
    params:
        out_dir=lambda wc, output: Path(output[0]).parent,
        code=code_version("pipeline"),
    resources:
        mem_mb=2000,
        runtime=20,
    group:
        "trials"
    shell:
        "python -m stabmargin process --config {input.cfg:q} --participant {wildcards.participant:q} "
        "--out-dir {params.out_dir:q} > {log:q} 2>&1"


rule aggregate_study1:
    input:
        expand(f"{RESULTS}/study1/participants/{{participant}}/outcomes.parquet", participant=PARTICIPANTS),
    output:
        multiext(f"{RESULTS}/study1/", "trial_outcomes.parquet", "qc.parquet", "gaps.parquet",
                 "quiet_com.parquet"),
        qc_summary=report(f"{RESULTS}/study1/qc_summary.csv", caption="../report/qc_summary.rst",
                          category="Quality control"),
        mos_peak=report(f"{RESULTS}/study1/mos_peak_summary.csv", caption="../report/mos_peak_summary.rst",
                        category="Study 1"),
        mos=report(f"{RESULTS}/study1/mos_summary.csv", caption="../report/mos_summary.rst",
                   category="Study 1"),
    conda:
        "../envs/stabmargin.yaml"
    log:
        f"{LOGS}/study1/aggregate.log",
    params:
        dirs=lambda wc, input: [str(Path(p).parent) for p in input],
        out_dir=lambda wc, output: Path(output[0]).parent,
        code=code_version("pipeline"),
    resources:
        mem_mb=2000,
        runtime=15,
    shell:
        "python -m stabmargin aggregate --out-dir {params.out_dir:q} {params.dirs:q} > {log:q} 2>&1"
