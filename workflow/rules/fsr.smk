# Feasible stability regions: one job per warm-start chain and start-state rule (parallel on a
# cluster), then one combine job. A chain is a condition, or one boundary of S' and S'' (their
# upper and lower sweeps share nothing). Points that start in double support (S, Pmid, Ppeak) are
# solved under every start-state rule of fsr.start_states; S' and S'' start in single support, so
# no rule applies and they are solved once. Solutions are cached in results/fsr/: later stages
# read the CSVs and never recompute them.
# The chains come from the package (stabmargin.fsr.sweep.fsr_chains, the same split that
# `fsr run` schedules) for the run's resolved model file, so the two cannot drift apart.
from stabmargin.fsr.parameters import read_model_config
from stabmargin.fsr.sweep import fsr_chains, starts_on_both_feet

START_STATES = config["fsr"]["start_states"]
_MODEL = read_model_config(config["fsr"]["model"], config["fsr"]["overrides"])
FSR_CHAINS = {}  # job -> (condition, options of `fsr solve`)
for _condition, _bounds in fsr_chains(_MODEL):
    if starts_on_both_feet(_condition, _MODEL):
        FSR_CHAINS.update({f"{_condition}.{rule}": (_condition, f"--start-state {rule}") for rule in START_STATES})
    elif _bounds:
        FSR_CHAINS[f"{_condition}_{_bounds[0]}"] = (_condition, f"--bound {_bounds[0]}")
    else:
        FSR_CHAINS[_condition] = (_condition, "")

# The time-resolved FSR (fsr.surface): one chain per anchor instant (P1 = Pmid, P2 = Ppeak) and
# start-state rule, then one combine job.
SURFACE = config["fsr"]["surface"]
SURFACE_CHAINS = ({f"{anchor}.{rule}": (anchor, rule) for anchor in ("P1", "P2")
                   for rule in SURFACE["start_states"]}
                  if config["fsr"]["enabled"] and SURFACE["enabled"] else {})


# Optional counterbalance trial as the first initial guess of every point (as in the thesis).
TRIAL_GUESS = config["fsr"].get("trial_guess")
if config["fsr"]["enabled"] and TRIAL_GUESS and TRIAL_GUESS["participant"] not in PARTICIPANTS:
    raise ValueError(f"fsr.trial_guess: participant {TRIAL_GUESS['participant']!r} is not in "
                     f"{config['dataset']['participants']}")


wildcard_constraints:
    chain="|".join(c.replace(".", r"\.") for c in FSR_CHAINS),
    surface_chain="|".join(c.replace(".", r"\.") for c in SURFACE_CHAINS) or "none",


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
        code=code_version("fsr"),
    script:
        "../scripts/write_ocp_model.py"


if TRIAL_GUESS:

    rule fsr_trial_guess:
        input:
            processed=multiext(
                f"{RESULTS}/study1/participants/{TRIAL_GUESS['participant']}/",
                "points.parquet", "timeseries.parquet", "outcomes.parquet", "qc.parquet",
            ),
        output:
            f"{RESULTS}/fsr/trial_guess.csv",
        conda:
            "../envs/stabmargin.yaml"
        log:
            f"{LOGS}/fsr/trial_guess.log",
        params:
            processed=lambda wc, input: Path(input.processed[0]).parent,
            trial=TRIAL_GUESS["trial"],
            duration_s=TRIAL_GUESS.get("duration_s", 1.0),
            code=code_version("pipeline", "fsr", "study2"),
        shell:
            "python -m stabmargin fsr trial-guess --processed-dir {params.processed:q} "
            "--trial {params.trial:q} "
            "--duration-s {params.duration_s:q} --out {output:q} > {log:q} 2>&1"


rule fsr_solve:
    input:
        model=rules.fsr_model.output[0],
        trial_guess=[f"{RESULTS}/fsr/trial_guess.csv"] if TRIAL_GUESS else [],
    output:
        batch=f"{RESULTS}/fsr/batches/{{chain}}.csv",
        solutions=directory(f"{RESULTS}/fsr/solutions/{{chain}}"),
    conda:
        "../envs/stabmargin.yaml"
    log:
        f"{LOGS}/fsr/batches/{{chain}}.log",
    threads: 1
    resources:
        mem_mb=3000,
        runtime=60,
    # Exit status 3 means some points failed: they are recorded as failed in the CSV (and left out
    # of the spline by fsr_combine), which is a result, not a crash.
    params:
        condition=lambda wc: FSR_CHAINS[wc.chain][0],
        options=lambda wc: FSR_CHAINS[wc.chain][1],
        trial=lambda wc, input: f"--trial-guess {input.trial_guess}" if TRIAL_GUESS else "",
        code=code_version("fsr", "study2"),
    shell:
        "python -m stabmargin fsr solve --config {input.model:q} --condition {params.condition:q} "
        "{params.options} {params.trial} --out {output.batch:q} --solutions-dir {output.solutions:q} "
        "> {log:q} 2>&1 || [ $? -eq 3 ]"


rule fsr_combine:
    input:
        model=rules.fsr_model.output[0],
        batches=expand(f"{RESULTS}/fsr/batches/{{chain}}.csv", chain=FSR_CHAINS),
    output:
        points=report(f"{RESULTS}/fsr/fsr_points.csv", caption="../report/fsr_points.rst", category="Study 2"),
        continuous=f"{RESULTS}/fsr/fsr_continuous.csv",
        start_states=report(f"{RESULTS}/fsr/fsr_start_states.csv", caption="../report/fsr_start_states.rst", category="Study 2"),
        timing=f"{RESULTS}/fsr/fsr_timing.csv",
    conda:
        "../envs/stabmargin.yaml"
    log:
        f"{LOGS}/fsr/combine.log",
    params:
        out_dir=lambda wc, output: Path(output.points).parent,
        code=code_version("fsr", "study2"),
    shell:
        "python -m stabmargin fsr combine --config {input.model:q} --out-dir {params.out_dir:q} "
        "{input.batches:q} > {log:q} 2>&1"


rule fsr_record:
    input:
        model=rules.fsr_model.output[0],
        continuous=rules.fsr_combine.output.continuous,
        solutions=expand(f"{RESULTS}/fsr/solutions/{{chain}}", chain=FSR_CHAINS),
    output:
        f"{REPORTS}/recordings/fsr/index.json",
    conda:
        "../envs/stabmargin.yaml"
    log:
        f"{LOGS}/fsr/record.log",
    params:
        out_dir=lambda wc, output: Path(output[0]).parent,
        code=code_version("fsr", "study2", "viz"),
    shell:
        "python -m stabmargin fsr record --config {input.model:q} --continuous {input.continuous:q} "
        "--out-dir {params.out_dir:q} {input.solutions:q} > {log:q} 2>&1"


rule fsr_surface_chain:
    input:
        model=rules.fsr_model.output[0],
        trial_guess=[f"{RESULTS}/fsr/trial_guess.csv"] if TRIAL_GUESS else [],
    output:
        f"{RESULTS}/fsr/surface/{{surface_chain}}.csv",
    conda:
        "../envs/stabmargin.yaml"
    log:
        f"{LOGS}/fsr/surface/{{surface_chain}}.log",
    threads: 1
    resources:
        mem_mb=3000,
        runtime=60,
    params:
        anchor=lambda wc: SURFACE_CHAINS[wc.surface_chain][0],
        rule=lambda wc: SURFACE_CHAINS[wc.surface_chain][1],
        trial=lambda wc, input: f"--trial-guess {input.trial_guess}" if TRIAL_GUESS else "",
        code=code_version("fsr", "study2"),
    shell:
        "python -m stabmargin fsr surface --config {input.model:q} --anchor {params.anchor:q} "
        "--start-state {params.rule:q} {params.trial} --out {output:q} > {log:q} 2>&1"


rule fsr_surface:
    input:
        model=rules.fsr_model.output[0],
        chains=expand(f"{RESULTS}/fsr/surface/{{surface_chain}}.csv", surface_chain=SURFACE_CHAINS),
    output:
        surface=report(f"{RESULTS}/fsr/fsr_surface.csv", caption="../report/fsr_surface.rst", category="Study 2"),
        timing=f"{RESULTS}/fsr/fsr_surface_timing.csv",
    conda:
        "../envs/stabmargin.yaml"
    log:
        f"{LOGS}/fsr/surface_combine.log",
    params:
        code=code_version("fsr", "study2"),
    shell:
        "python -m stabmargin fsr surface-combine --config {input.model:q} --out {output.surface:q} "
        "{input.chains:q} > {log:q} 2>&1"
