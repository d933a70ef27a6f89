# Rerun recordings: one .rrd per trial (markers, sticks, CoM per model, xCoM, BoS, platform, MoS,
# force plates' CoP and GRF),
# drawn from what `process` wrote for the participant (nothing recomputed).


rule record_participant:
    input:
        sheets(),
        processed=multiext(f"{RESULTS}/study1/participants/{{participant}}/", "points.parquet",
                 "timeseries.parquet", "qc.parquet", "forceplates.parquet"),
        segment_model=config["segment_model"],
        cfg=f"{RESULTS}/config/record.yaml",
    output:
        f"{REPORTS}/recordings/{{participant}}/index.json",
    conda:
        "../envs/stabmargin.yaml"
    log:
        f"{LOGS}/recordings/{{participant}}.log",
    params:
        out_dir=lambda wc, output: Path(output[0]).parent,
        processed=lambda wc, input: Path(input.processed[0]).parent,
        code=code_version("pipeline", "viz"),
    resources:
        mem_mb=2000,
        runtime=20,
    group:
        "trials"
    shell:
        "python -m stabmargin record --config {input.cfg:q} --participant {wildcards.participant:q} "
        "--processed-dir {params.processed:q} --out-dir {params.out_dir:q} > {log:q} 2>&1"


if SURFACE_CHAINS:

    rule record_xi:
        input:
            series=f"{RESULTS}/lateral/xi_series.csv",
            surface=f"{RESULTS}/fsr/fsr_surface.csv",
        output:
            f"{REPORTS}/recordings/xi/index.json",
        conda:
            "../envs/stabmargin.yaml"
        log:
            f"{LOGS}/recordings/xi.log",
        params:
            out_dir=lambda wc, output: Path(output[0]).parent,
            code=code_version("fsr", "viz"),
        resources:
            mem_mb=2000,
            runtime=20,
        shell:
            "python -m stabmargin record-xi --series {input.series:q} --surface {input.surface:q} "
            "--out-dir {params.out_dir:q} > {log:q} 2>&1"
