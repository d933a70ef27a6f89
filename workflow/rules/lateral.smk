# Adjusted lateral MoS on the large leftward perturbations against the FSRs (Study 2); with the
# time-resolved FSR (fsr.surface) also ξ(t) along every trial.
SURFACE_FILE = [f"{RESULTS}/fsr/fsr_surface.csv"] if SURFACE_CHAINS else []
SUBJECT_FILE = [f"{RESULTS}/fsr/subjects/fsr_continuous.csv"] if SUBJECT_CHAINS else []


rule lateral_mos:
    input:
        cfg=f"{RESULTS}/config/lateral.yaml",
        segment_model=config["segment_model"],
        qc=f"{RESULTS}/study1/qc.parquet",
        timeseries=expand(f"{RESULTS}/study1/participants/{{participant}}/timeseries.parquet",
                          participant=PARTICIPANTS),
        fsr=f"{RESULTS}/fsr/fsr_continuous.csv",
        points=f"{RESULTS}/fsr/fsr_points.csv",
        surface=SURFACE_FILE,
        subjects=SUBJECT_FILE,
    output:
        mos=f"{RESULTS}/lateral/mos.csv",
        anova=report(f"{RESULTS}/lateral/anova.csv", caption="../report/lateral_anova.rst", category="Study 2"),
        lmm=report(f"{RESULTS}/lateral/lmm.csv", caption="../report/lateral_lmm.rst", category="Study 2"),
        lmm_tests=report(f"{RESULTS}/lateral/lmm_tests.csv", caption="../report/lateral_lmm_tests.rst", category="Study 2"),
        table=report(f"{RESULTS}/lateral/table_6_3.csv", caption="../report/table_6_3.rst", category="Study 2"),
        figure_p1=report(f"{RESULTS}/lateral/figure_6_4.svg", caption="../report/figure_6_4.rst", category="Study 2"),
        figure_p2=report(f"{RESULTS}/lateral/figure_6_6.svg", caption="../report/figure_6_6.rst", category="Study 2"),
        figure_fsr=report(f"{RESULTS}/lateral/figure_fsr.svg", caption="../report/figure_fsr.rst", category="Study 2"),
        start_states=report(f"{RESULTS}/lateral/table_6_3_start_states.csv", caption="../report/table_6_3_start_states.rst", category="Study 2"),
        figure_start_states=report(f"{RESULTS}/lateral/figure_fsr_start_states.svg", caption="../report/figure_fsr_start_states.rst", category="Study 2"),
        other=multiext(f"{RESULTS}/lateral/", "figure_fsr.pdf", "figure_fsr_start_states.pdf", "strategy_qc.csv", "posthoc.csv", "outliers.csv",
                       "table_6_3.tex", "figure_6_4.pdf", "figure_6_6.pdf", "lateral_meta.json"),
        xi=[f"{RESULTS}/lateral/{name}" for name in ("xi_series.csv", "xi_summary.csv", "table_xi.csv",
            "figure_fsr_surface.svg", "figure_fsr_surface.pdf", "figure_xi_series.svg",
            "figure_xi_series.pdf")] if SURFACE_CHAINS else [],
        subjects=[f"{RESULTS}/lateral/{name}.csv" for name in ("mos_subject", "subject_specific",
                  "table_subject_specific", "strategy_effect_subject")] if SUBJECT_CHAINS else [],
    conda:
        "../envs/stabmargin.yaml"
    log:
        f"{LOGS}/lateral/mos.log",
    params:
        surface=lambda wc, input: f"--surface {input.surface[0]}" if input.surface else "",
        subjects=lambda wc, input: f"--subjects {input.subjects[0]}" if input.subjects else "",
        code=code_version("study2", "fsr"),
    shell:
        "python -m stabmargin lateral --config {input.cfg:q} --fsr {input.fsr:q} {params.surface} "
        "{params.subjects} "
        "> {log:q} 2>&1"
