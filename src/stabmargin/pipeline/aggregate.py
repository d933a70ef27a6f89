"""Study-level tables from the per-participant tables of the trial chain."""
from __future__ import annotations

from pathlib import Path

import pandas as pd

from stabmargin.io.tables import write_csv_atomic
from stabmargin.pipeline.participant import write_tables

#: per-participant table -> study table name
STUDY_TABLES = {"outcomes": "trial_outcomes", "qc": "qc", "gaps": "gaps", "quiet": "quiet_com"}


def aggregate(participant_dirs: list[str | Path], out_dir: Path) -> dict[str, pd.DataFrame]:
    """Concatenate outcomes, QC, gap and quiet-stance tables of every participant folder."""
    tables = {}
    for part, name in STUDY_TABLES.items():
        frames = [pd.read_parquet(Path(d) / f"{part}.parquet") for d in participant_dirs]
        frames = [f for f in frames if len(f)]
        tables[name] = pd.concat(frames, ignore_index=True) if frames else pd.DataFrame()
    write_tables(tables, {name: out_dir / f"{name}.parquet" for name in tables})
    summaries = {"qc_summary": qc_summary(tables["qc"]),
                 "mos_peak_summary": mos_peak_summary(tables["trial_outcomes"]),
                 "mos_summary": mos_summary(tables["trial_outcomes"])}
    for name, df in summaries.items():
        write_csv_atomic(df, out_dir / f"{name}.csv")
    return tables


QC_COLUMNS = ["participant", "trial", "condition", "direction", "n_frames", "n_gaps_filled",
              "n_gaps_left", "n_samples_filled", "never_seen_markers", "onset_frame",
              "onset_source", "window_end_frame", "window_end_source", "velocity_frame",
              "floor_source", "stepped"]


def qc_summary(qc: pd.DataFrame) -> pd.DataFrame:
    """The QC columns a reader checks first, one row per trial."""
    return qc[[c for c in QC_COLUMNS if c in qc.columns]] if len(qc) else pd.DataFrame(columns=QC_COLUMNS)


def mos_peak_summary(outcomes: pd.DataFrame) -> pd.DataFrame:
    """Mean and SD of MoS_peak (m) over trials per direction × magnitude × model × definition,
    with MoS_hull at the same instant beside it."""
    cols = ["direction", "magnitude", "model", "mos_peak_definition"]
    stats = ["n_trials", "mos_peak_mean_m", "mos_peak_sd_m", "mos_hull_at_peak_mean_m",
             "mos_hull_at_peak_sd_m"]
    if "mos_peak_m" not in outcomes.columns:
        return pd.DataFrame(columns=[*cols, *stats])
    rows = outcomes.dropna(subset=["mos_peak_m"])
    if "mos_hull_at_peak_m" not in rows.columns:  # outcomes written before issue 19
        rows = rows.assign(mos_hull_at_peak_m=float("nan"))
    g = rows.groupby(cols)
    return g.agg(n_trials=("mos_peak_m", "count"), mos_peak_mean_m=("mos_peak_m", "mean"),
                 mos_peak_sd_m=("mos_peak_m", "std"),
                 mos_hull_at_peak_mean_m=("mos_hull_at_peak_m", "mean"),
                 mos_hull_at_peak_sd_m=("mos_hull_at_peak_m", "std")).reset_index()


#: whole-trial minima of the margins, by axis and of the hull (``summary_rows`` of the trial chain)
MINIMA = {"mos_ap_min_m": "mos_ap_min_mean_m", "mos_ml_min_m": "mos_ml_min_mean_m",
          "mos_hull_min_m": "mos_hull_min_mean_m"}


def mos_summary(outcomes: pd.DataFrame) -> pd.DataFrame:
    """Mean over trials of each trial's whole-trial minimum of MoS_AP, MoS_ML and MoS_hull (m),
    per condition × direction × magnitude × model (every condition, gait included; one row per
    trial and model, whatever the MoS_peak definitions)."""
    cols = ["condition", "direction", "magnitude", "model"]
    if outcomes.empty or not set(MINIMA) <= set(outcomes.columns):
        return pd.DataFrame(columns=[*cols, "n_trials", *MINIMA.values()])
    keys = [c for c in ("participant", "trial", "model") if c in outcomes.columns]
    per_trial = outcomes.drop_duplicates(subset=keys)
    # a trial without a direction or magnitude (quiet stance, gait) is one group, not dropped
    per_trial = per_trial.assign(**{c: per_trial[c].fillna("") for c in cols[:3]})
    g = per_trial.groupby(cols, sort=True)
    out = g.agg(n_trials=("model", "size"), **{new: (old, "mean") for old, new in MINIMA.items()})
    return out.reset_index()
