"""Participant and trial sheets: loading and validation that reports every bad row at once.

What one cell says is checked against the sheets' JSON schema (``schemas/sheets.schema.yaml``,
package data), row by row; what needs more than one row, the other sheet or the file system
(unknown participant, duplicates, file paths, one file under two trials) is checked here.
"""
from __future__ import annotations

import math
from pathlib import Path

import jsonschema
import pandas as pd
import yaml

# package data: found wherever the package is installed
SCHEMA_PATH = Path(__file__).resolve().parents[1] / "schemas" / "sheets.schema.yaml"
SCHEMA = yaml.safe_load(SCHEMA_PATH.read_text(encoding="utf-8"))
PARTICIPANT_COLUMNS = SCHEMA["$defs"]["participant"]["required"]
TRIAL_COLUMNS = SCHEMA["$defs"]["trial"]["required"]
# How a TSV cell spells a boolean (the schema says which columns are boolean).
TRUE_WORDS = {"true", "yes", "1"}
FALSE_WORDS = {"false", "no", "0"}


class SheetError(ValueError):
    """One or more rows of a sheet are invalid; the message lists every problem."""


def _read(path: Path, required: list[str], problems: list[str]) -> pd.DataFrame:
    try:
        df = pd.read_csv(path, sep="\t", dtype=str, keep_default_na=False)
    except FileNotFoundError:
        problems.append(f"{path}: sheet not found")
        return pd.DataFrame(columns=required)
    except pd.errors.EmptyDataError:
        problems.append(f"{path}: the sheet is empty (no header row)")
        return pd.DataFrame(columns=required)
    except (UnicodeDecodeError, pd.errors.ParserError) as exc:
        reason = str(exc).splitlines()[0][:120]
        problems.append(f"{path}: not a tab-separated text sheet ({reason})")
        return pd.DataFrame(columns=required)
    missing = [c for c in required if c not in df.columns]
    if missing:
        problems.append(f"{path}: missing column(s) {', '.join(missing)}")
        return pd.DataFrame(columns=required)
    return df.fillna("")  # a short line's missing cells are empty, not NaN


def _number(text: str) -> float | str:
    try:
        value = float(text)
    except ValueError:
        return text
    return value if math.isfinite(value) else text  # "nan", "inf" are no measurements


def _boolean(text: str) -> bool | str:
    word = text.strip().lower()
    return True if word in TRUE_WORDS else False if word in FALSE_WORDS else text


def _typed(row: dict[str, str], schema: dict) -> dict:
    """The row as the schema reads it: each cell by the type its column declares; an empty
    cell of an optional column is absent."""
    read = {"number": _number, "boolean": _boolean}
    out = {}
    for col, text in row.items():
        spec = schema["properties"].get(col, {})
        if text == "" and (col not in schema["required"] or spec.get("x-may-be-empty")):
            continue
        out[col] = read.get(spec.get("type"), str)(text)
    return out


def _message(error: jsonschema.ValidationError, row: dict[str, str], typed: dict) -> str:
    """The problem of one cell, worded by the failing subschema's ``x-message``."""
    column = str(error.path[0]) if error.path else ""
    fields = {k: v for k, v in error.schema.items() if k.isidentifier()}
    fields.update(column=column, value=row.get(column, ""), number=typed.get(column))
    try:
        return error.schema["x-message"].format(**fields)
    except (KeyError, ValueError, TypeError):  # a rule without (or with a bad) template
        return f"{column} {fields['value']!r}: {error.message}" if column else error.message


def _validator(kind: str) -> jsonschema.protocols.Validator:
    # the row schema is referenced from the whole file so that its $refs resolve; a column
    # whose cells may be empty (x-may-be-empty: filled later, e.g. from the C3D file) is
    # required in the header only
    defs = dict(SCHEMA["$defs"])
    row = dict(defs[kind])
    row["required"] = [c for c in row["required"]
                       if not row["properties"].get(c, {}).get("x-may-be-empty")]
    defs[kind] = row
    return jsonschema.Draft202012Validator({"$defs": defs, "$ref": f"#/$defs/{kind}"})


def _where(path: Path, kind: str, i: int, row) -> str:
    """A row as the user finds it: the sheet, its line (the header is line 1) and its id."""
    name = row["participant"] if kind == "participant" else f"{row['participant']}/{row['trial']}"
    return f"{path} row {i + 2} ({kind} '{name}')"


def _cell_problems(df: pd.DataFrame, kind: str, path: Path) -> list[str]:
    """Per-cell problems of every row, the first failing rule of each cell only."""
    validator, schema, problems = _validator(kind), SCHEMA["$defs"][kind], []
    for i, row in zip(df.index, df.to_dict("records")):
        typed = _typed(row, schema)
        seen: set = set()
        for error in validator.iter_errors(typed):
            cell = tuple(error.path)[:1]
            if cell not in seen:
                seen.add(cell)
                problems.append(f"{_where(path, kind, i, row)}: {_message(error, row, typed)}")
    return problems


def _check_participants(df: pd.DataFrame, path: Path, problems: list[str]) -> None:
    problems += _cell_problems(df, "participant", path)
    for pid in df["participant"][df["participant"].duplicated()]:
        problems.append(f"{path}: participant '{pid}' is listed more than once")


def _check_trials(df: pd.DataFrame, path: Path, root: Path, known: set[str],
                  problems: list[str]) -> None:
    problems += _cell_problems(df, "trial", path)
    for i, row in df.iterrows():
        where = _where(path, "trial", i, row)
        if row["participant"] not in known:
            problems.append(f"{where}: unknown participant '{row['participant']}'")
        target = (root / row["file"]).resolve()  # follows symbolic links
        if not target.is_relative_to(root.resolve()):
            problems.append(f"{where}: file '{row['file']}' is outside the data folder "
                            f"{root}")
        elif not target.is_file():
            problems.append(f"{where}: file '{root / row['file']}' does not exist")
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
    for col in ("onset_frame", "end_frame"):  # optional events: NaN where not given
        cells = trials[col] if col in trials else pd.Series([""] * len(trials), index=trials.index)
        trials[col] = pd.to_numeric(cells.replace("", None), errors="coerce")
    people = people.copy()
    # every number column of the schema: a float, NaN where the cell is empty or the column
    # absent (optional measurements, filled later from the C3D files where they hold them)
    for col, spec in SCHEMA["$defs"]["participant"]["properties"].items():
        if spec.get("type") == "number":
            cells = people.get(col, pd.Series([""] * len(people), index=people.index))
            people[col] = pd.to_numeric(cells.replace("", None), errors="coerce")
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
