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
                 "mos_peak_summary": mos_peak_summary(tables["trial_outcomes"])}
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
    """Mean and SD of MoS_peak (m) over trials per direction × magnitude × model × definition."""
    cols = ["direction", "magnitude", "model", "mos_peak_definition"]
    if "mos_peak_m" not in outcomes.columns:
        return pd.DataFrame(columns=[*cols, "n_trials", "mos_peak_mean_m", "mos_peak_sd_m"])
    g = outcomes.dropna(subset=["mos_peak_m"]).groupby(cols)["mos_peak_m"]
    return g.agg(n_trials="count", mos_peak_mean_m="mean", mos_peak_sd_m="std").reset_index()
