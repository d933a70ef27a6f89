# The validated configuration of the run, defaults filled: every stage reads this one file.
localrules:
    resolved_config,


rule resolved_config:
    output:
        f"{RESULTS}/config.resolved.yaml",
    conda:
        "../envs/stabmargin.yaml"
    log:
        f"{LOGS}/resolved_config.log",
    params:
        cfg=config,
    resources:
        mem_mb=500,
        runtime=5,
    script:
        "../scripts/write_config.py"
