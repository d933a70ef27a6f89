# The bundled simulated cohort, generated deterministically from the seed when configured.
if config["dataset"]["simulated"]:

    rule simulate_cohort:
        input:
            parameters=config["cohort"]["parameters"],
        output:
            participants=config["dataset"]["participants"],
            trials=config["dataset"]["trials"],
        conda:
            "../envs/stabmargin.yaml"
        log:
            f"{LOGS}/simulate_cohort.log",
        resources:
            mem_mb=2000,
            runtime=15,
        params:
            out_dir=lambda wc, output: Path(output.trials).parent,
            seed=config["cohort"]["seed"],
            n=config["cohort"]["n_participants"],
        shell:
            "python -m stabmargin cohort --out {params.out_dir} --seed {params.seed} "
            "--participants {params.n} --config {input.parameters} > {log} 2>&1"
