"""Study-level tables from the per-participant tables of the trial chain."""
from __future__ import annotations

from pathlib import Path

import pandas as pd

from .batch import write_tables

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
    return tables
