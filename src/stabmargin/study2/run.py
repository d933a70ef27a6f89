"""`lateral` subcommand: adjusted lateral MoS of the large leftward trials, mixed ANOVAs, Table 6.3,
phase-space figures (Figures 6.4/6.6 style)."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from stabmargin.study2 import analysis as lateral
from stabmargin.study2.figures import (fsr_figure, phase_figure, start_state_figure,
                                       surface_figure, xi_figure)
from stabmargin.fsr.rules import START_STATES

#: why a part of Study 2 has no rows (issue 18: a study without quiet trials or platform markers)
NO_QUIET = ("not available: the study has no quiet-stance trial (the quiet-stance ξ, its "
            "Table 6.3 rows and its ANOVA need one)")
NO_PLATFORM = ("not available: the platform's motion is not tracked (no platform markers), so "
               "P1 and P2, instants of the platform velocity, cannot be found")


def read_processed(results: Path, cfg: dict) -> tuple[pd.DataFrame, dict[str, pd.DataFrame]]:
    """The trial chain's QC table and, per participant, the time series of the segment model's
    reference variant (WFM: the thesis' 13-segment Winter model): read once, used by every table
    of the lateral stage."""
    from stabmargin.kinematics.segments import SegmentModel

    reference = SegmentModel.from_yaml(cfg["segment_model"]).reference
    qc = pd.read_parquet(results / "study1" / "qc.parquet")
    series = {pid: pd.read_parquet(results / "study1" / "participants" / pid / "timeseries.parquet",
                                   filters=[("model", "==", reference)])
              for pid in qc["participant"].unique()}
    return qc, series


def lateral_tables(processed, fsr_by_rule: dict[str, pd.DataFrame], cfg: dict,
                   fsr_of=None, large_left_only: bool = False) -> tuple[pd.DataFrame, pd.DataFrame]:
    """ξ rows (start-state rule × trial × event × FSR model) and the per-trial strategy QC of the
    whole cohort, from the CoM of the segment model's reference variant (WFM: the thesis'
    13-segment Winter model); one set of rows per continuous FSR in ``fsr_by_rule``.
    ``fsr_of(participant, rule)``: the FSR to use instead (the subject-specific ones);
    ``large_left_only``: no quiet-stance rows. ``processed``: :func:`read_processed`'s."""
    qc, series = processed
    threshold = cfg["lateral"]["strategy_threshold_m"]
    rows, decisions = [], []
    for pid, trials in qc.groupby("participant"):
        ts_all = series[pid]
        for t in trials.itertuples():
            ids = {"participant": pid, "trial": t.trial}
            ts = ts_all[ts_all["trial"] == t.trial]
            for rule, fsr in fsr_by_rule.items():
                ids_rule = {"start_state": rule, **ids}
                large_left = (t.condition == "perturbation" and t.magnitude == "large"
                              and t.direction == "left")
                if large_left and not getattr(t, "platform_markers_used", 1):
                    # P1/P2 are instants of the platform's motion, unknown without its markers
                    if rule == next(iter(fsr_by_rule)):
                        decisions.append({**ids, "strategy": None, "note": NO_PLATFORM})
                    continue
                if large_left:
                    own = fsr_of(pid, rule) if fsr_of else fsr
                    r, d = lateral.trial_mos_rows(ts, own, t.omega0_ml_rad_s, int(t.onset_frame),
                                                  float(t.cfg_window_s), threshold, ids_rule,
                                                  cfg["lateral"]["strategy_baseline_s"])
                    rows += r
                    if rule == next(iter(fsr_by_rule)):  # the strategy does not depend on the FSR
                        decisions.append({k: v for k, v in d.items() if k != "start_state"})
                elif t.condition == "quiet" and not large_left_only:
                    rows += lateral.quiet_mos_rows(ts, fsr, t.omega0_ml_rad_s, ids_rule)
    return pd.DataFrame(rows), pd.DataFrame(decisions)


def read_surface(path, rule: str, fsr: pd.DataFrame) -> dict:
    """The time-resolved FSR of start-state rule ``rule`` from ``fsr_surface.csv``: its points,
    the interpolant (on the continuous FSR's c̄ grid, ``fsr``), the model's BoS width, the
    anchor instants and the end of the waveform."""
    from stabmargin.fsr.continuous import BoundarySurface

    points = pd.read_csv(path)
    points = points[points["start_state"] == rule]
    if points.empty:
        raise ValueError(f"{path}: no time-resolved FSR for start-state rule {rule!r}")
    anchors = {name: float(points.loc[points["instant"] == name, "platform_time_s"].iloc[0])
               for name in ("P1", "P2")}
    grid = np.sort(fsr["c_bar"].unique())
    return {"points": points, "surface": BoundarySurface(points, float(np.median(np.diff(grid)))),
            "l_b_m": float(points["l_B_m"].dropna().iloc[0]), "anchors": anchors,
            "end_s": float(points["platform_time_s"].max())}


def xi_tables(processed, decisions: pd.DataFrame, rule: str,
              surface: dict) -> dict[str, pd.DataFrame]:
    """ξ(t) of every large leftward trial against the time-resolved FSR (``xi_series``), its
    minimum and time per trial (``xi_summary``) and per strategy (``table_xi``)."""
    from stabmargin.study2 import xi_series as xs

    qc, by_participant = processed
    qc = qc.set_index(["participant", "trial"])
    series = []
    tracked = decisions[decisions["note"] != NO_PLATFORM] if "note" in decisions else decisions
    for pid, trials in tracked.groupby("participant"):
        ts_all = by_participant[pid]
        for d in trials.itertuples():
            t = qc.loc[(pid, d.trial)]
            ids = {"start_state": rule, "participant": pid, "trial": d.trial,
                   "strategy": d.strategy}
            series.append(xs.trial_xi_series(
                ts_all[ts_all["trial"] == d.trial], surface["surface"], surface["l_b_m"],
                float(t["omega0_ml_rad_s"]), int(t["onset_frame"]), float(t["cfg_window_s"]),
                surface["anchors"], surface["end_s"], ids))
    series = pd.concat(series, ignore_index=True) if series else pd.DataFrame(
        columns=["start_state", "participant", "trial", "strategy", "frame", "time_s",
                 "platform_time_s", "event", "c_bar", "l_b_m", "xcom_velocity_m", "boundary_m",
                 "xi_cm"])
    summary = xs.xi_summary(series)
    return {"xi_series": series, "xi_summary": summary,
            "table_xi": xs.xi_strategy_table(summary)}


def subject_tables(processed, mos: pd.DataFrame, anova: pd.DataFrame, rule: str,
                   subjects_csv, cfg: dict) -> dict[str, pd.DataFrame]:
    """ξ at P1/P2 with each participant's own FSR (``mos_subject``), its change against the
    generic FSR per trial (``subject_specific``) and per event x strategy x model
    (``table_subject_specific``), and the strategy effect of the mixed ANOVA with either FSR
    (``strategy_effect_subject``)."""
    from stabmargin.study2 import subject_compare as sc

    own_fsr = sc.read_subject_fsrs(subjects_csv, rule)
    missing = sorted(set(mos.loc[mos["event"] != "quiet", "participant"]) - set(own_fsr))
    if missing:
        raise ValueError(f"{subjects_csv}: no subject-specific FSR of participant(s) {missing}")
    by_rule = {rule: None}
    rows, _ = lateral_tables(processed, by_rule, cfg, fsr_of=lambda pid, _rule: own_fsr[pid],
                             large_left_only=True)
    anova_own = event_anovas(rows, cfg)["anova"]
    changes = sc.change_table(mos, rows)
    return {"mos_subject": rows, "subject_specific": changes,
            "table_subject_specific": sc.change_summary(changes),
            "strategy_effect_subject": sc.strategy_effects(anova, anova_own)}


def complete_trials(data: pd.DataFrame) -> pd.DataFrame:
    """Trials with a ξ for every FSR model of their event (a boundary is NaN where the FSR did
    not converge at that trial's c̄); the others are left out of the ANOVA and counted in mos.csv."""
    n_models = data["fsr_model"].nunique()
    ok = data.dropna(subset=["mos_cm"]).groupby(["participant", "trial"])["fsr_model"].transform("nunique")
    return data.loc[ok[ok == n_models].index]


def event_anovas(mos: pd.DataFrame, cfg: dict) -> dict[str, pd.DataFrame]:
    """Per perturbation event the thesis' mixed ANOVA (within FSR model, between strategy) with
    its post hoc tests, and the linear mixed model of the same cases (a random intercept per
    participant, so that a participant with both strategies is one person); quiet stance: the
    one-way repeated-measures ANOVA only.

    Returns
    -------
    dict
        ``anova``, ``posthoc``, ``outliers`` (cases the outlier rule removed), ``lmm`` (fixed
        effects and variances) and ``lmm_tests`` (a Wald χ² per term), each with an ``event``
        column; every event has rows in ``anova``, ``lmm`` and ``lmm_tests``, if only to say
        why nothing was computed.
    """
    from stabmargin import stats

    st, lat = cfg["statistics"], cfg["lateral"]
    lmm_cfg = {"method": lat["lmm"]["method"], "random_effects": lat["lmm"]["random_effects"]}
    sources = ["strategy", "fsr_model", "interaction"]
    out: dict[str, list] = {k: [] for k in ("anova", "posthoc", "outliers", "lmm", "lmm_tests")}

    def keep(event, **tables):
        for name, table in tables.items():
            out[name].append(table.assign(event=event))

    for event, data in mos.groupby("event"):
        data = complete_trials(data)
        if event == "quiet":
            keep(event, **dict(zip(("lmm", "lmm_tests"), stats.lmm_not_fitted(
                "quiet stance has no strategy factor: the one-way repeated-measures ANOVA is "
                "the analysis", sources, lmm_cfg))))
        if event == "quiet" and data["participant"].nunique() >= 3:
            cell = data.groupby(["participant", "fsr_model"], as_index=False)["mos_cm"].mean()
            res = stats.rm_anova_oneway(cell, "mos_cm", "fsr_model", "participant",
                                        correction=st["sphericity_correction"], alpha=st["alpha"],
                                        sphericity_alpha=st["sphericity_alpha"])
            keep(event, anova=pd.DataFrame([{"effect": "fsr_model", **res}]))
            continue
        if event == "quiet" or data.empty or data["strategy"].nunique() < 2:
            keep(event, anova=pd.DataFrame([{"effect": "not computed",
                                             "note": "too few complete cases (quiet: 3 participants; "
                                                     "perturbations: two strategies)"}]))
            if event != "quiet":  # the model says itself why it cannot be fitted
                keep(event, **dict(zip(("lmm", "lmm_tests"), stats.mixed_lmm(
                    data, "mos_cm", "fsr_model", "strategy", alpha=st["alpha"], **lmm_cfg))))
            continue
        a, p, x = stats.run_mixed_design(data, "mos_cm", "fsr_model", "strategy",
                                         outlier_rule=lat["outlier_rule"],
                                         correction=st["sphericity_correction"], alpha=st["alpha"],
                                         sphericity_alpha=st["sphericity_alpha"])
        fixed, tests = stats.run_mixed_lmm(data, "mos_cm", "fsr_model", "strategy",
                                           outlier_rule=lat["outlier_rule"], alpha=st["alpha"],
                                           **lmm_cfg)
        keep(event, anova=a, posthoc=p, outliers=x, lmm=fixed, lmm_tests=tests)
    tables = {k: pd.concat(v, ignore_index=True) if v else pd.DataFrame() for k, v in out.items()}
    for name in ("lmm", "lmm_tests"):  # the event first: these tables are read per event
        t = tables[name]
        tables[name] = t[["event"] + [c for c in t.columns if c != "event"]] if len(t) else t
    return tables


def start_state_table(mos_all: pd.DataFrame) -> pd.DataFrame:
    """Table 6.3 (``lateral.summary_table``) under every start-state rule side by side: one row
    per event, strategy and FSR model, one ``mos_cm_<rule>`` column per rule (Hof's does not
    depend on the rule)."""
    keys = ["event", "strategy", "fsr_model"]
    t = pd.concat([lateral.summary_table(part).assign(start_state=rule)
                   for rule, part in mos_all.groupby("start_state")], ignore_index=True)
    wide = t.pivot_table(index=keys, columns="start_state", values="mean_sd_cm", aggfunc="first")
    order = {r: i for i, r in enumerate(START_STATES)}
    wide = wide[sorted(wide.columns, key=lambda c: order.get(c, len(order)))]
    wide.columns = [f"mos_cm_{c}" for c in wide.columns]
    return wide.join(t.groupby(keys)["n"].max()).reset_index()


def cmd_lateral(args) -> None:
    """Adjusted lateral MoS (Hof, S, Pmid, Ppeak) at P1, P2 and quiet stance; strategy per trial;
    mixed ANOVAs with Greenhouse–Geisser correction and Bonferroni post hoc, and the linear mixed
    model with a random intercept per participant; Table 6.3; figures."""
    from stabmargin.config import load_config
    from stabmargin.io.tables import write_csv_atomic, write_json_atomic, write_text_atomic

    cfg = load_config(args.config)
    results = Path(cfg["results_dir"])
    out = results / "lateral"
    rule = cfg["lateral"]["fsr_start_state"]
    in_file = lateral.start_states_in(args.fsr)
    rules = in_file or [rule]
    if rule not in rules:
        raise ValueError(f"{args.fsr}: lateral.fsr_start_state {rule!r} was not computed "
                         f"(the file has {rules})")
    # the configured rule first: it decides the analysis; the others are its sensitivity
    by_rule = {r: lateral.read_continuous_fsr(args.fsr, r if in_file else None)
               for r in [rule] + [r for r in rules if r != rule]}
    fsr = by_rule[rule]
    processed = read_processed(results, cfg)
    mos_all, decisions = lateral_tables(processed, by_rule, cfg)
    if mos_all.empty:
        untracked = [f"{d['participant']}/{d['trial']}" for d in decisions.to_dict("records")
                     if d.get("note") == NO_PLATFORM] if len(decisions) else []
        raise ValueError("no large leftward perturbation or quiet trial to analyse" + (
            f": the large leftward trials ({', '.join(untracked)}) have no platform markers, "
            "and P1/P2 are instants of the platform's motion; run without the FSR stages "
            "(fsr.enabled: false) or with the platform tracked" if untracked else ""))
    surface = read_surface(args.surface, rule, fsr) if args.surface else None
    xi = xi_tables(processed, decisions, rule, surface) if surface else {}
    mos = mos_all[mos_all["start_state"] == rule].reset_index(drop=True)
    analyses = event_anovas(mos, cfg)
    own = subject_tables(processed, mos, analyses["anova"], rule, args.subjects, cfg) \
        if args.subjects else {}
    table = lateral.summary_table(mos)
    has_quiet = bool((mos["event"] == "quiet").any())
    if not has_quiet:  # said in the tables the report shows, not left to an absent row
        analyses["anova"] = pd.concat([analyses["anova"], pd.DataFrame(
            [{"event": "quiet", "effect": "not computed", "note": NO_QUIET}])], ignore_index=True)
        table = pd.concat([table, pd.DataFrame(
            [{"event": "quiet", "strategy": "quiet", "fsr_model": m, "n": 0,
              "mean_sd_cm": "n/a (no quiet-stance trial)"} for m in lateral.EVENT_MODELS["quiet"]]
        )], ignore_index=True)
    sensitivity = start_state_table(mos_all)
    out.mkdir(parents=True, exist_ok=True)
    for name, df in {"mos": mos, "strategy_qc": decisions, **analyses, "table_6_3": table,
                     "table_6_3_start_states": sensitivity, **xi, **own}.items():
        write_csv_atomic(df, out / f"{name}.csv")
    if surface:
        surface_figure(surface["points"], surface["surface"], out / "figure_fsr_surface")
        xi_figure(xi["xi_series"], out / "figure_xi_series")
    write_text_atomic(lateral.summary_latex(table), out / "table_6_3.tex")
    for event, name in (("P1", "figure_6_4"), ("P2", "figure_6_6")):
        phase_figure(mos, fsr, event, out / name)
    points = pd.read_csv(Path(args.fsr).with_name("fsr_points.csv"))
    if "start_state" in points:
        fsr_figure(points[points["start_state"] == rule], fsr, out / "figure_fsr")
    else:
        fsr_figure(points, fsr, out / "figure_fsr")
    start_state_figure(points, out / "figure_fsr_start_states")
    write_json_atomic({"strategy_threshold_m": cfg["lateral"]["strategy_threshold_m"],
                       "outlier_rule": cfg["lateral"]["outlier_rule"], "fsr": str(args.fsr),
                       "fsr_start_state": rule, "start_states_computed": rules,
                       "lmm": cfg["lateral"]["lmm"],
                       "quiet_stance": "available" if has_quiet else NO_QUIET,
                       "surface": str(args.surface) if args.surface else None,
                       "subjects": str(args.subjects) if args.subjects else None},
                      out / "lateral_meta.json")
    strategies = decisions["strategy"].value_counts().to_dict() if len(decisions) else {}
    print(f"lateral: {len(mos)} rows, strategies {strategies} -> {out}")


def add_parser(sub) -> None:
    p = sub.add_parser("lateral", help="adjusted lateral MoS, strategies and mixed ANOVAs",
                       description=cmd_lateral.__doc__)
    p.add_argument("--config", default="config/config.yaml", help="workflow configuration (YAML)")
    p.add_argument("--fsr", required=True, help="continuous FSR CSV of the fsr stage (results/fsr/fsr_continuous.csv)")
    p.add_argument("--subjects", default=None,
                   help="subject-specific FSRs of the fsr stage (results/fsr/subjects/"
                        "fsr_continuous.csv): adds ξ at P1/P2 with each participant's own FSR "
                        "beside the generic one (mos_subject.csv, subject_specific.csv, "
                        "table_subject_specific.csv, strategy_effect_subject.csv)")
    p.add_argument("--surface", default=None,
                   help="time-resolved FSR of the fsr stage (results/fsr/fsr_surface.csv): adds "
                        "ξ(t) along every large leftward trial (xi_series.csv, xi_summary.csv, "
                        "table_xi.csv, figures)")
    p.set_defaults(func=cmd_lateral)
