"""Study 2 figures: phase space per event (Figures 6.4/6.6 style), the FSR boundaries beside
Hof's, and the boundaries under each start-state rule."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from stabmargin.fsr.hof import hof_boundary
from stabmargin.io.figures import save_figure
from stabmargin.study2 import analysis as lateral

STRATEGY_COLOURS = {"fBoS": "#1f77b4", "dBoS": "#d62728", "quiet": "#2ca02c"}


MODEL_STYLES = {"Hof": ("k", "--"), "S": ("#1f77b4", "-"), "Pmid": ("#ff7f0e", "-"), "Ppeak": ("#9467bd", "-")}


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
    save_figure(fig, base)


def fsr_figure(points: pd.DataFrame, fsr: pd.DataFrame, base: Path) -> None:
    """Every FSR condition's boundary (ċ/ω0, cm) against c̄ beside Hof's; converged points as dots,
    failed points as crosses on Hof's line (where they were sought)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 4.3))
    c = np.linspace(0, 1.5, 151)
    l_b = float(points["l_B_m"].iloc[0])
    ax.plot(c, 100 * hof_boundary(c, l_b), "k--", label="Hof (upper)")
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
    save_figure(fig, base)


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
        ax.plot(c, 100 * hof_boundary(c, l_b), "k-", lw=0.8, label="Hof")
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
    save_figure(fig, base)


def surface_figure(points: pd.DataFrame, surface, base: Path) -> None:
    """The time-resolved FSR: the upper boundary ċ_max/ω0 (cm) over c̄ and the platform time,
    filled contours of the interpolant (blank where undefined), the solved points as dots,
    failed ones as crosses, the instants of P1 and P2 as lines (SVG and PDF)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t = np.linspace(surface.instants[0], surface.instants[-1], 121)
    grid = 100 * surface.at_instants(t)
    fig, ax = plt.subplots(figsize=(6.4, 4.3))
    filled = ax.contourf(surface.cbar, t, np.ma.masked_invalid(grid), levels=16, cmap="viridis")
    fig.colorbar(filled, ax=ax, label="upper boundary ċ/ω0 (cm, negative = rightward)")
    ok = points["success"].astype(str).str.lower() == "true"
    ax.scatter(points.loc[ok, "cbar"], points.loc[ok, "platform_time_s"], s=8, color="w",
               edgecolor="k", lw=0.4, label="converged point", zorder=3)
    ax.scatter(points.loc[~ok, "cbar"], points.loc[~ok, "platform_time_s"], marker="x",
               color="r", label="failed point", zorder=3)
    for name in ("P1", "P2"):
        at = points.loc[points["instant"] == name, "platform_time_s"]
        if len(at):
            ax.axhline(float(at.iloc[0]), color="w", lw=0.8, ls="--")
            ax.text(1.0, float(at.iloc[0]), f" {name}", va="center", ha="left", fontsize=8)
    ax.set_xlabel("c̄ (CoM position in BoS widths from the right boundary)")
    ax.set_ylabel("platform time after onset (s)")
    ax.set_title("Time-resolved FSR (perturbation, leftward platform)")
    ax.legend(fontsize=7, frameon=True, loc="lower left")
    fig.tight_layout()
    save_figure(fig, base)


def xi_figure(series: pd.DataFrame, base: Path) -> None:
    """ξ(t) per strategy: mean ± SD over trials against the time after onset (cm), each trial
    thin; ξ at P1 and P2 marked (SVG and PDF)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    step = float(np.median(np.diff(np.sort(series["time_s"].unique())))) if len(series) > 1 else 0.01
    binned = series.assign(t=(series["time_s"] / step).round() * step)
    for strategy, g in binned.groupby("strategy"):
        colour = STRATEGY_COLOURS.get(strategy)
        for _, trial in g.groupby(["participant", "trial"]):
            ax.plot(trial["t"], trial["xi_cm"], color=colour, lw=0.3, alpha=0.35)
        stats = g.groupby("t")["xi_cm"].agg(["mean", "std"])
        n = g.groupby(["participant", "trial"]).ngroups
        ax.plot(stats.index, stats["mean"], color=colour, lw=1.8, label=f"{strategy} (n={n})")
        ax.fill_between(stats.index, stats["mean"] - stats["std"], stats["mean"] + stats["std"],
                        color=colour, alpha=0.15, lw=0)
        for event, marker in (("P1", "o"), ("P2", "s")):
            at = g[g["event"] == event]
            ax.errorbar(at["time_s"].mean(), at["xi_cm"].mean(), yerr=at["xi_cm"].std(),
                        xerr=at["time_s"].std(), fmt=marker, color=colour, ms=5, mec="k",
                        capsize=2, zorder=4)
    ax.axhline(0, color="0.5", lw=0.7)
    ax.set_xlabel("time after the perturbation onset (s)  (○ P1, □ P2: mean ± SD)")
    ax.set_ylabel("ξ(t), adjusted lateral MoS (cm)")
    ax.set_title("ξ(t) against the time-resolved FSR")
    ax.legend(fontsize=7, frameon=False)
    fig.tight_layout()
    save_figure(fig, base)
