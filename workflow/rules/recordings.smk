# Rerun recordings: one .rrd per trial (markers, sticks, CoM per model, xCoM, BoS, platform, MoS).


rule record_participant:
    input:
        sheets(),
        participant_c3d,
        **definitions(),
        cfg=rules.resolved_config.output[0],
    output:
        f"{REPORTS}/recordings/{{participant}}/index.json",
    conda:
        "../envs/stabmargin.yaml"
    log:
        f"{LOGS}/recordings/{{participant}}.log",
    params:
        out_dir=lambda wc, output: Path(output[0]).parent,
    resources:
        mem_mb=2000,
        runtime=20,
    group:
        "trials"
    shell:
        "python -m stabmargin record --config {input.cfg} --participant {wildcards.participant} "
        "--out-dir {params.out_dir} > {log} 2>&1"
