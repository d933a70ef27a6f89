"""`lateral` subcommand: adjusted lateral MoS of the large leftward trials, mixed ANOVAs, Table 6.3,
phase-space figures (Figures 6.4/6.6 style)."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from . import lateral
from .fsr.rules import START_STATES

STRATEGY_COLOURS = {"fBoS": "#1f77b4", "dBoS": "#d62728", "quiet": "#2ca02c"}
MODEL_STYLES = {"Hof": ("k", "--"), "S": ("#1f77b4", "-"), "Pmid": ("#ff7f0e", "-"), "Ppeak": ("#9467bd", "-")}


def lateral_tables(results: Path, fsr_by_rule: dict[str, pd.DataFrame],
                   cfg: dict) -> tuple[pd.DataFrame, pd.DataFrame]:
    """ξ rows (start-state rule × trial × event × FSR model) and the per-trial strategy QC of the
    whole cohort, from the CoM of the segment model's reference variant (WFM: the thesis'
    13-segment Winter model); one set of rows per continuous FSR in ``fsr_by_rule``."""
    from .anthropometry import SegmentModel

    reference = SegmentModel.from_yaml(cfg["segment_model"]).reference
    qc = pd.read_parquet(results / "study1" / "qc.parquet")
    threshold = cfg["lateral"]["strategy_threshold_m"]
    rows, decisions = [], []
    for pid, trials in qc.groupby("participant"):
        ts_all = pd.read_parquet(results / "study1" / "participants" / pid / "timeseries.parquet",
                                 filters=[("model", "==", reference)])
        for t in trials.itertuples():
            ids = {"participant": pid, "trial": t.trial}
            ts = ts_all[ts_all["trial"] == t.trial]
            for rule, fsr in fsr_by_rule.items():
                ids_rule = {"start_state": rule, **ids}
                if t.condition == "perturbation" and t.magnitude == "large" and t.direction == "left":
                    r, d = lateral.trial_mos_rows(ts, fsr, t.omega0_ml_rad_s, int(t.onset_frame),
                                                  float(t.cfg_window_s), threshold, ids_rule,
                                                  cfg["lateral"]["strategy_baseline_s"])
                    rows += r
                    if rule == next(iter(fsr_by_rule)):  # the strategy does not depend on the FSR
                        decisions.append({k: v for k, v in d.items() if k != "start_state"})
                elif t.condition == "quiet":
                    rows += lateral.quiet_mos_rows(ts, fsr, t.omega0_ml_rad_s, ids_rule)
    return pd.DataFrame(rows), pd.DataFrame(decisions)


def complete_trials(data: pd.DataFrame) -> pd.DataFrame:
    """Trials with a ξ for every FSR model of their event (a boundary is NaN where the FSR did
    not converge at that trial's c̄); the others are left out of the ANOVA and counted in mos.csv."""
    n_models = data["fsr_model"].nunique()
    ok = data.dropna(subset=["mos_cm"]).groupby(["participant", "trial"])["fsr_model"].transform("nunique")
    return data.loc[ok[ok == n_models].index]


def event_anovas(mos: pd.DataFrame, cfg: dict) -> tuple[pd.DataFrame, pd.DataFrame, pd.DataFrame]:
    """Mixed ANOVA per perturbation event (within FSR model, between strategy); quiet: within only."""
    from . import stats

    st, lat = cfg["statistics"], cfg["lateral"]
    anovas, posthocs, excluded = [], [], []
    for event, data in mos.groupby("event"):
        data = complete_trials(data)
        if event == "quiet" and data["participant"].nunique() >= 3:
            cell = data.groupby(["participant", "fsr_model"], as_index=False)["mos_cm"].mean()
            res = stats.rm_anova_oneway(cell, "mos_cm", "fsr_model", "participant",
                                        correction=st["sphericity_correction"], alpha=st["alpha"],
                                        sphericity_alpha=st["sphericity_alpha"])
            anovas.append(pd.DataFrame([{"event": event, "effect": "fsr_model", **res}]))
            continue
        if event == "quiet" or data.empty or data["strategy"].nunique() < 2:
            anovas.append(pd.DataFrame([{"event": event, "effect": "not computed",
                                         "note": "too few complete cases (quiet: 3 participants; "
                                                 "perturbations: two strategies)"}]))
            continue
        a, p, x = stats.run_mixed_design(data, "mos_cm", "fsr_model", "strategy",
                                         outlier_rule=lat["outlier_rule"],
                                         correction=st["sphericity_correction"], alpha=st["alpha"],
                                         sphericity_alpha=st["sphericity_alpha"])
        anovas.append(a.assign(event=event))
        posthocs.append(p.assign(event=event))
        excluded.append(x.assign(event=event))
    cat = lambda parts: pd.concat(parts, ignore_index=True) if parts else pd.DataFrame()  # noqa: E731
    return cat(anovas), cat(posthocs), cat(excluded)


def phase_figure(mos: pd.DataFrame, fsr: pd.DataFrame, event: str, base: Path) -> None:
    """FSR boundaries and every trial's state at one event, in BoS widths (SVG and PDF)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(5.5, 4.2))
    c = np.linspace(0, 1, 101)
    for model in lateral.EVENT_MODELS[event]:
        colour, style = MODEL_STYLES[model]
        ax.plot(c, lateral.boundary_function(fsr, model)(c, 1.0), style, color=colour, label=f"{model} FSR")
    states = mos[(mos["event"] == event) & (mos["fsr_model"] == "Hof")]
    for strategy, g in states.groupby("strategy"):
        ax.scatter(g["c_bar"], g["xcom_velocity_m"] / g["l_b_m"], s=18, color=STRATEGY_COLOURS.get(strategy),
                   label=f"{strategy} trials (n={len(g)})", zorder=3)
    ax.axhline(0, color="0.7", lw=0.6)
    ax.set_xlabel("c̄ (CoM position in BoS widths from the right boundary)")
    ax.set_ylabel("ċ / (ω0 ℓ_B)  (negative = rightward)")
    ax.set_title(f"States at {event} against the FSR boundaries")
    ax.legend(fontsize=7, frameon=False)
    fig.tight_layout()
    for suffix in (".svg", ".pdf"):
        fig.savefig(base.with_suffix(suffix), metadata={"Date": None} if suffix == ".svg" else {"CreationDate": None})
    plt.close(fig)


def fsr_figure(points: pd.DataFrame, fsr: pd.DataFrame, base: Path) -> None:
    """Every FSR condition's boundary (ċ/ω0, cm) against c̄ beside Hof's; converged points as dots,
    failed points as crosses on Hof's line (where they were sought)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 4.3))
    c = np.linspace(0, 1.5, 151)
    l_b = float(points["l_B_m"].iloc[0])
    ax.plot(c, 100 * lateral.hof_boundary(c, l_b), "k--", label="Hof (upper)")
    colours = {"S": "#1f77b4", "S_left": "#17becf", "S_right": "#bcbd22", "Pmid": "#ff7f0e", "Ppeak": "#9467bd"}
    for cond, g in points.groupby("condition"):
        for bound, gb in g.groupby("bound"):
            ok = gb[gb["success"].astype(str).str.lower() == "true"].sort_values("cbar")
            bad = gb[gb["success"].astype(str).str.lower() != "true"]
            style = "-" if bound == "upper" else ":"
            ax.plot(ok["cbar"], 100 * ok["boundary_m"], style, marker="o", ms=4, color=colours.get(cond),
                    label=f"{cond} ({bound})")
            ax.scatter(bad["cbar"], 100 * bad["hof_boundary_m"], marker="x", color=colours.get(cond), zorder=3)
    for cond in ("S", "Pmid", "Ppeak"):
        rows = fsr[fsr["condition"] == cond]
        ax.plot(rows["c_bar"], 100 * rows["boundary_m"], "-", lw=0.8, alpha=0.5, color=colours[cond])
    ax.set_xlabel("c̄ (CoM position in BoS widths from the right boundary)")
    ax.set_ylabel("boundary ċ/ω0 (cm, negative = rightward)")
    ax.set_title("Feasible stability regions (× = point that failed)")
    ax.legend(fontsize=6.5, frameon=False, ncol=2)
    fig.tight_layout()
    for suffix in (".svg", ".pdf"):
        fig.savefig(base.with_suffix(suffix), metadata={"Date": None} if suffix == ".svg" else {"CreationDate": None})
    plt.close(fig)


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


START_STATE_STYLES = {"free": "-", "lift_only": "--", "foot_at_rest": ":"}


def start_state_figure(points: pd.DataFrame, base: Path) -> None:
    """The upper boundaries of S, Pmid and Ppeak under every start-state rule beside Hof's (cm);
    failed points as crosses on Hof's line."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    if "start_state" not in points:
        points = points.assign(start_state="free")
    conds = ("S", "Pmid", "Ppeak")
    fig, axes = plt.subplots(1, 3, figsize=(10, 3.6), sharey=True)
    l_b = float(points["l_B_m"].iloc[0])
    c = np.linspace(0, 1, 101)
    for ax, cond in zip(axes, conds):
        ax.plot(c, 100 * lateral.hof_boundary(c, l_b), "k-", lw=0.8, label="Hof")
        g = points[(points["condition"] == cond) & (points["bound"] == "upper")]
        for rule, gr in g.groupby("start_state", sort=False):
            ok = gr[gr["success"].astype(str).str.lower() == "true"].sort_values("cbar")
            bad = gr[gr["success"].astype(str).str.lower() != "true"]
            colour = MODEL_STYLES.get(cond, ("k", "-"))[0]
            ax.plot(ok["cbar"], 100 * ok["boundary_m"], START_STATE_STYLES.get(rule, "-"),
                    marker="o", ms=3.5, color=colour, label=rule)
            ax.scatter(bad["cbar"], 100 * bad["hof_boundary_m"], marker="x", color=colour, zorder=3)
        ax.set_title(cond)
        ax.set_xlabel("c̄")
        ax.legend(fontsize=7, frameon=False)
    axes[0].set_ylabel("upper boundary ċ/ω0 (cm, negative = rightward)")
    fig.suptitle("FSR under each start-state rule (× = failed point)", fontsize=10)
    fig.tight_layout()
    for suffix in (".svg", ".pdf"):
        fig.savefig(base.with_suffix(suffix), metadata={"Date": None} if suffix == ".svg" else {"CreationDate": None})
    plt.close(fig)


def cmd_lateral(args) -> None:
    """Adjusted lateral MoS (Hof, S, Pmid, Ppeak) at P1, P2 and quiet stance; strategy per trial;
    mixed ANOVAs with Greenhouse–Geisser correction and Bonferroni post hoc; Table 6.3; figures."""
    from .config import load_config
    from .atomic import write_csv_atomic, write_json_atomic, write_text_atomic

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
    mos_all, decisions = lateral_tables(results, by_rule, cfg)
    if mos_all.empty:
        raise ValueError("no large leftward perturbation or quiet trial to analyse")
    mos = mos_all[mos_all["start_state"] == rule].reset_index(drop=True)
    anova, posthoc, excluded = event_anovas(mos, cfg)
    table = lateral.summary_table(mos)
    sensitivity = start_state_table(mos_all)
    out.mkdir(parents=True, exist_ok=True)
    for name, df in {"mos": mos, "strategy_qc": decisions, "anova": anova, "posthoc": posthoc,
                     "outliers": excluded, "table_6_3": table,
                     "table_6_3_start_states": sensitivity}.items():
        write_csv_atomic(df, out / f"{name}.csv")
    write_text_atomic(table.pivot_table(index=["event", "strategy"], columns="fsr_model",
                                        values="mean_sd_cm", aggfunc="first").to_latex(),
                      out / "table_6_3.tex")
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
                       "fsr_start_state": rule, "start_states_computed": rules},
                      out / "lateral_meta.json")
    print(f"lateral: {len(mos)} rows, strategies {decisions['strategy'].value_counts().to_dict()} -> {out}")


def add_parser(sub) -> None:
    p = sub.add_parser("lateral", help="adjusted lateral MoS, strategies and mixed ANOVAs",
                       description=cmd_lateral.__doc__)
    p.add_argument("--config", default="config/config.yaml", help="workflow configuration (YAML)")
    p.add_argument("--fsr", required=True, help="continuous FSR CSV of the fsr stage (results/fsr/fsr_continuous.csv)")
    p.set_defaults(func=cmd_lateral)
