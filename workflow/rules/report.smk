# The run's HTML report: methods from the configuration used, every table and figure, recordings.


localrules:
    report,


rule report:
    input:
        cfg=rules.resolved_config.output[0],
        segment_model=config["segment_model"],
        products=report_inputs(),
    output:
        f"{REPORTS}/index.html",
    conda:
        "../envs/stabmargin.yaml"
    log:
        f"{LOGS}/report.log",
    shell:
        "python -m stabmargin report --config {input.cfg} > {log} 2>&1"
