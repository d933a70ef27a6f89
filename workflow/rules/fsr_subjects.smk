# Subject-specific FSRs (fsr.subject_specific): the six-body model scaled to each participant
# with a large leftward perturbation; one job per participant x condition (S, Pmid, Ppeak) x
# start-state rule, so that a cluster spreads them over nodes; then one combine job.
_OWN = config["fsr"]["subject_specific"]
if config["dataset"]["simulated"]:
    SUBJECT_PARTICIPANTS = PARTICIPANTS
else:
    _large_left = _trials["include"] & (_trials["condition"] == "perturbation") \
        & (_trials["magnitude"] == "large") & (_trials["direction"] == "left")
    SUBJECT_PARTICIPANTS = sorted(set(_trials.loc[_large_left, "participant"]))
SUBJECT_CHAINS = ({f"{c}.{rule}": (c, rule) for c in ("S", "Pmid", "Ppeak")
                   for rule in _OWN["start_states"]}
                  if config["fsr"]["enabled"] and _OWN["enabled"] and SUBJECT_PARTICIPANTS else {})


wildcard_constraints:
    subject_chain="|".join(c.replace(".", r"\.") for c in SUBJECT_CHAINS) or "none",


rule fsr_subject_bodies:
    input:
        cfg=f"{RESULTS}/config/fsr_bodies.yaml",
        sheets=sheets(),
        segment_model=config["segment_model"],
        qc=f"{RESULTS}/study1/qc.parquet",
        timeseries=expand(f"{RESULTS}/study1/participants/{{participant}}/timeseries.parquet",
                          participant=SUBJECT_PARTICIPANTS),
    output:
        f"{RESULTS}/fsr/subjects/bodies.csv",
    conda:
        "../envs/stabmargin.yaml"
    log:
        f"{LOGS}/fsr/subjects/bodies.log",
    params:
        code=code_version("fsr", "study2"),
    shell:
        "python -m stabmargin fsr bodies --config {input.cfg:q} --out {output:q} > {log:q} 2>&1"


rule fsr_subject_solve:
    input:
        model=rules.fsr_model.output[0],
        bodies=rules.fsr_subject_bodies.output[0],
        trial_guess=[f"{RESULTS}/fsr/trial_guess.csv"] if TRIAL_GUESS else [],
    output:
        f"{RESULTS}/fsr/subjects/batches/{{participant}}/{{subject_chain}}.csv",
    conda:
        "../envs/stabmargin.yaml"
    log:
        f"{LOGS}/fsr/subjects/{{participant}}/{{subject_chain}}.log",
    threads: 1
    resources:
        mem_mb=3000,
        runtime=60,
    # exit status 3: some points failed, recorded as failed (a result, not a crash)
    params:
        condition=lambda wc: SUBJECT_CHAINS[wc.subject_chain][0],
        rule=lambda wc: SUBJECT_CHAINS[wc.subject_chain][1],
        trial=lambda wc, input: f"--trial-guess {input.trial_guess}" if TRIAL_GUESS else "",
        code=code_version("fsr", "study2"),
    shell:
        "python -m stabmargin fsr solve --config {input.model:q} --condition {params.condition:q} "
        "--start-state {params.rule:q} --bodies {input.bodies:q} --participant {wildcards.participant:q} "
        "{params.trial} --out {output:q} > {log:q} 2>&1 || [ $? -eq 3 ]"


rule fsr_subject_combine:
    input:
        model=rules.fsr_model.output[0],
        bodies=rules.fsr_subject_bodies.output[0],
        batches=expand(f"{RESULTS}/fsr/subjects/batches/{{participant}}/{{subject_chain}}.csv",
                       participant=SUBJECT_PARTICIPANTS, subject_chain=SUBJECT_CHAINS),
    output:
        points=report(f"{RESULTS}/fsr/subjects/fsr_points.csv", caption="../report/fsr_subjects.rst", category="Study 2"),
        continuous=f"{RESULTS}/fsr/subjects/fsr_continuous.csv",
        timing=f"{RESULTS}/fsr/subjects/fsr_timing.csv",
    conda:
        "../envs/stabmargin.yaml"
    log:
        f"{LOGS}/fsr/subjects/combine.log",
    params:
        out_dir=lambda wc, output: Path(output.points).parent,
        code=code_version("fsr", "study2"),
    shell:
        "python -m stabmargin fsr subjects-combine --config {input.model:q} --bodies {input.bodies:q} "
        "--out-dir {params.out_dir:q} {input.batches:q} > {log:q} 2>&1"
