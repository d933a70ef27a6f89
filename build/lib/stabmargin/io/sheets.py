"""Participant and trial sheets: loading and validation that reports every bad row at once."""
from __future__ import annotations

import math
import re
from pathlib import Path

import pandas as pd

PARTICIPANT_COLUMNS = ["participant", "sex", "age_y", "height_m", "mass_kg"]
TRIAL_COLUMNS = ["participant", "trial", "file", "condition", "direction", "magnitude", "include"]
CONDITIONS = {"static", "quiet", "perturbation", "gait"}
DIRECTIONS = {"forward", "backward", "left", "right"}
MAGNITUDES = {"small", "large"}
TRUE_WORDS = {"true", "yes", "1"}
FALSE_WORDS = {"false", "no", "0"}
# Participant and trial ids name folders and files of the outputs: letters, digits, "_", "-" and
# "." (not leading, never ".."), so that no id can point outside its output folder.
ID_PATTERN = re.compile(r"[A-Za-z0-9][A-Za-z0-9_.-]{0,63}")
# Plausible adult ranges (SI); a value outside is almost always a unit error (cm for m, g for kg).
PLAUSIBLE = {"height_m": (0.5, 2.5), "mass_kg": (10.0, 300.0),
             "trochanteric_height_m": (0.3, 1.5)}


class SheetError(ValueError):
    """One or more rows of a sheet are invalid; the message lists every problem."""


def _read(path: Path, required: list[str], problems: list[str]) -> pd.DataFrame:
    try:
        df = pd.read_csv(path, sep="\t", dtype=str, keep_default_na=False)
    except FileNotFoundError:
        problems.append(f"{path}: sheet not found")
        return pd.DataFrame(columns=required)
    missing = [c for c in required if c not in df.columns]
    if missing:
        problems.append(f"{path}: missing column(s) {', '.join(missing)}")
        return pd.DataFrame(columns=required)
    return df


def _check_id(kind: str, value: str, where: str, problems: list[str]) -> None:
    if not value.strip():
        problems.append(f"{where}: empty {kind} id")
    elif value != value.strip():
        problems.append(f"{where}: {kind} id {value!r} has leading or trailing spaces")
    elif not ID_PATTERN.fullmatch(value) or ".." in value:
        problems.append(f"{where}: {kind} id {value!r} may hold only letters, digits, '_', '-' "
                        "and single '.' (it names output folders)")


def _check_quantity(col: str, text: str, where: str, problems: list[str]) -> None:
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not (math.isfinite(value) and value > 0):
        problems.append(f"{where}: {col} '{text}' is not a positive number")
        return
    lo, hi = PLAUSIBLE[col]
    if not lo <= value <= hi:
        problems.append(f"{where}: {col} {value:g} is outside the plausible range [{lo:g}, {hi:g}] "
                        "(unit?)")


def _check_participants(df: pd.DataFrame, path: Path, problems: list[str]) -> None:
    for i, row in df.iterrows():
        where = f"{path} row {i + 2} (participant '{row['participant']}')"
        _check_id("participant", row["participant"], where, problems)
        for col in ("height_m", "mass_kg"):
            _check_quantity(col, row[col], where, problems)
        troch = row.get("trochanteric_height_m", "")
        if troch:
            _check_quantity("trochanteric_height_m", troch, where, problems)
        if row["sex"] not in {"F", "M", ""}:
            problems.append(f"{where}: sex '{row['sex']}' is not F or M")
    for pid in df["participant"][df["participant"].duplicated()]:
        problems.append(f"{path}: participant '{pid}' is listed more than once")


def _check_trials(df: pd.DataFrame, path: Path, root: Path, known: set[str],
                  problems: list[str]) -> None:
    for i, row in df.iterrows():
        where = f"{path} row {i + 2} (trial '{row['participant']}/{row['trial']}')"
        _check_id("trial", row["trial"], where, problems)
        if row["participant"] not in known:
            problems.append(f"{where}: unknown participant '{row['participant']}'")
        target = (root / row["file"]).resolve()  # follows symbolic links
        if not target.is_relative_to(root.resolve()):
            problems.append(f"{where}: file '{row['file']}' is outside the data folder {root}")
        elif not target.is_file():
            problems.append(f"{where}: file '{root / row['file']}' does not exist")
        if row["condition"] not in CONDITIONS:
            problems.append(f"{where}: condition '{row['condition']}' not in {sorted(CONDITIONS)}")
        if row["condition"] == "perturbation":
            if row["direction"] not in DIRECTIONS:
                problems.append(f"{where}: direction '{row['direction']}' not in {sorted(DIRECTIONS)}")
            if row["magnitude"] not in MAGNITUDES:
                problems.append(f"{where}: magnitude '{row['magnitude']}' not in {sorted(MAGNITUDES)}")
        if row["include"].strip().lower() not in TRUE_WORDS | FALSE_WORDS:
            problems.append(f"{where}: include '{row['include']}' is not true or false")
    dup = df.duplicated(["participant", "trial"], keep="first")
    for _, row in df[dup].iterrows():
        problems.append(f"{path}: trial '{row['participant']}/{row['trial']}' is listed more than once")
    # one recording analysed under two names would count twice in every mean
    files = pd.Series([str((root / f).resolve()) for f in df["file"]], index=df.index)
    for f, rows in files.groupby(files).groups.items():
        if len(rows) > 1:
            names = ", ".join(f"'{df.at[r, 'participant']}/{df.at[r, 'trial']}' (row {r + 2})"
                              for r in rows)
            problems.append(f"{path}: file '{f}' is listed under {len(rows)} trials: {names}")


def load_sheets(participants_path: str | Path, trials_path: str | Path,
                root: str | Path | None = None) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Read and validate both sheets; raise one SheetError listing every problem found.

    ``root`` is the folder trial file paths are relative to (default: the trial sheet's folder).
    Returns the participant sheet and the included trials, with ``path`` (absolute file path)
    and boolean ``include`` columns.
    """
    participants_path, trials_path = Path(participants_path), Path(trials_path)
    root = Path(root) if root is not None else trials_path.parent
    problems: list[str] = []
    people = _read(participants_path, PARTICIPANT_COLUMNS, problems)
    trials = _read(trials_path, TRIAL_COLUMNS, problems)
    _check_participants(people, participants_path, problems)
    _check_trials(trials, trials_path, root, set(people["participant"]), problems)
    if problems:
        raise SheetError(f"{len(problems)} problem(s) in the input sheets:\n  " + "\n  ".join(problems))
    trials = trials.copy()
    trials["include"] = trials["include"].str.strip().str.lower().isin(TRUE_WORDS)
    trials["path"] = [str((root / f).resolve()) for f in trials["file"]]
    for col in ("reason",):
        if col not in trials:
            trials[col] = ""
    people = people.copy()
    for col in ("height_m", "mass_kg"):
        people[col] = people[col].astype(float)
    troch = people.get("trochanteric_height_m", pd.Series([""] * len(people)))
    people["trochanteric_height_m"] = pd.to_numeric(troch.replace("", None), errors="coerce")
    return people, trials


def participant_sheets(dataset: dict, participant: str) -> tuple[pd.Series, pd.DataFrame]:
    """One participant's sheet row and included trials, every row of both sheets checked.

    ``dataset``: the configuration's ``dataset`` section (``participants``, ``trials``, ``root``).
    """
    people, trials = load_sheets(dataset["participants"], dataset["trials"], dataset["root"])
    row = people[people["participant"] == participant]
    if row.empty:
        raise ValueError(f"participant '{participant}' is not in {dataset['participants']}")
    return row.iloc[0], trials[trials["participant"] == participant]
