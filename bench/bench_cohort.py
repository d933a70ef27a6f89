"""Generation time of the whole simulated cohort and numbers that let a reader judge realism.

    python bench/bench_cohort.py [--keep DIR] [--figures DIR]

Target (issue 3): the whole cohort (10 participants x 22 trials) in < 120 s on 2 cores.
Prints wall time, strategy counts, quiet-stance sway, perturbation responses, margins of
stability from the true CoM and BoS, and gap statistics; optionally saves figures.
"""
from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import pandas as pd

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))

from stabmargin.cohort.generate import generate, load_config  # noqa: E402

TARGET_S = 120.0
G = 9.81


def trial_numbers(folder: Path, pid: str, trial: str, onset: float, troch_m: float) -> dict:
    """Sway and response numbers of one trial from its ground truth (CoM relative to platform)."""
    t = pd.read_parquet(folder / "truth" / f"{pid}_{trial}.parquet")
    plat = t[["platform_x_m", "platform_y_m"]].to_numpy()
    com = t[["com_x_m", "com_y_m"]].to_numpy() - plat
    vel = np.gradient(com, 0.01, axis=0)
    xcom = com + vel / np.sqrt(G / (np.array([1.24, 1.34]) * troch_m))
    lo = t[["bos_ap_min_m", "bos_ml_min_m"]].to_numpy() - plat
    hi = t[["bos_ap_max_m", "bos_ml_max_m"]].to_numpy() - plat
    mos = np.minimum(hi - xcom, xcom - lo)
    o = int(onset) - 1 if np.isfinite(onset) else 0
    win = slice(o, o + 200)
    d = com[win] - com[o]
    return {"sd_ap_mm": 1e3 * com[:, 0].std(), "sd_ml_mm": 1e3 * com[:, 1].std(),
            "path_mm_s": 1e3 * np.mean(np.linalg.norm(np.diff(com, axis=0), axis=1)) * 100,
            "exc_ap_mm": 1e3 * d[:, 0][np.argmax(np.abs(d[:, 0]))],
            "exc_ml_mm": 1e3 * d[:, 1][np.argmax(np.abs(d[:, 1]))],
            "mos_ap_min_cm": 100 * mos[win, 0].min(), "mos_ml_min_cm": 100 * mos[win, 1].min()}


def realism(folder: Path) -> pd.DataFrame:
    truth = pd.read_csv(folder / "truth" / "trials_truth.tsv", sep="\t")
    troch = pd.read_csv(folder / "participants.tsv", sep="\t").set_index("participant")
    rows = []
    for r in truth.itertuples():
        nums = trial_numbers(folder, r.participant, r.trial, float(r.onset_frame),
                             troch.loc[r.participant, "trochanteric_height_m"])
        kind = r.trial.rsplit("_", 1)[0] if r.trial[-1].isdigit() else r.trial
        rows.append({"participant": r.participant, "kind": kind, "strategy": r.strategy, **nums})
    return pd.DataFrame(rows)


def figures(folder: Path, out: Path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    out.mkdir(parents=True, exist_ok=True)
    truth = pd.read_csv(folder / "truth" / "trials_truth.tsv", sep="\t")
    picks = [truth[truth.trial == "bwd_small_1"].iloc[0], truth[truth.trial == "left_small_1"].iloc[0],
             truth[truth.strategy == "fbos"].iloc[0], truth[truth.strategy == "dbos"].iloc[0]]
    fig, axes = plt.subplots(2, 4, figsize=(15, 6), sharex=True)
    for col, r in enumerate(picks):
        t = pd.read_parquet(folder / "truth" / f"{r.participant}_{r.trial}.parquet")
        ax = 0 if "wd" in r.trial else 1
        axis = "xy"[ax]
        time_s = t.time_s - (r.onset_frame - 1) / 100
        rel = lambda c: 100 * (t[c] - t[f"platform_{axis}_m"])
        axes[0, col].plot(time_s, rel(f"com_{axis}_m"), label="CoM")
        for edge in ("min", "max"):
            axes[0, col].plot(time_s, rel(f"bos_{['ap', 'ml'][ax]}_{edge}_m"), "k--", lw=0.8)
        axes[0, col].plot(time_s, 100 * t[f"platform_{axis}_m"], color="gray", label="platform")
        axes[0, col].set_title(f"{r.participant} {r.trial} ({r.strategy})")
        axes[0, col].set_ylabel(f"{axis} rel. platform (cm)")
        axes[1, col].plot(time_s, 100 * t["com_z_m"], label="CoM height")
        axes[1, col].set_xlabel("time from onset (s)")
        axes[1, col].set_ylabel("z (cm)")
    axes[0, 0].legend()
    fig.tight_layout()
    fig.savefig(out / "cohort_traces.png", dpi=110)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--keep", help="write the cohort here instead of a temporary folder")
    parser.add_argument("--figures", help="save figures into this folder")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(args.keep or tmp)
        t0 = time.perf_counter()
        summary = generate(folder, load_config(), log=lambda *a: None)
        wall = time.perf_counter() - t0
        print(f"cohort: {summary['n_trials']} trials in {wall:.1f} s "
              f"(target < {TARGET_S:.0f} s: {'ok' if wall < TARGET_S else 'SLOW'})")
        print(f"large leftward strategies: {summary['strategies_large']}")
        df = realism(folder)
        pd.set_option("display.width", 160)
        print(df.groupby(["kind", "strategy"]).mean(numeric_only=True).round(1).to_string())
        gaps = pd.read_csv(folder / "truth" / "gaps.tsv", sep="\t")
        print(f"gaps: {len(gaps)} ({len(gaps) / summary['n_trials']:.1f}/trial), median "
              f"{gaps.n_frames.median():.0f} frames, {int((gaps.n_frames > 10).sum())} longer than 10")
        if args.figures:
            figures(folder, Path(args.figures))
    return 0 if wall < TARGET_S else 1


if __name__ == "__main__":
    raise SystemExit(main())
