"""``fsr bodies`` and ``fsr subjects-combine``: the subject-specific FSR's inputs and tables
(``fsr solve --bodies B --participant P`` solves one participant's condition)."""
from __future__ import annotations

import sys
import warnings
from pathlib import Path

import pandas as pd

#: the conditions the adjusted lateral MoS needs (``analysis.EVENT_MODELS``)
SUBJECT_CONDITIONS = ("S", "Pmid", "Ppeak")


def add_parsers(sub, common) -> None:
    """Register ``bodies`` and ``subjects-combine`` on the ``fsr`` subparsers."""
    b = sub.add_parser("bodies", help="per participant the body that scales the six-body model "
                                      "(height, mass, trochanteric height, stance BoS width, ω0)")
    b.add_argument("--config", required=True,
                   help="workflow configuration (its dataset, lateral, segment_model and "
                        "results_dir sections)")
    b.add_argument("--out", required=True)
    c = sub.add_parser("subjects-combine", parents=[common],
                       help="subject-specific batch CSVs -> fsr_points.csv and fsr_continuous.csv "
                            "(one FSR per participant and start-state rule)")
    c.add_argument("inputs", nargs="+")
    c.add_argument("--bodies", required=True, help="bodies.csv of `fsr bodies`")
    c.add_argument("--out-dir", required=True)


def body_of(bodies_csv, participant: str) -> dict:
    """One participant's row of ``bodies.csv``."""
    bodies = pd.read_csv(bodies_csv)
    row = bodies[bodies["participant"] == participant]
    if row.empty:
        raise ValueError(f"{bodies_csv}: no body for participant {participant!r} (has "
                         f"{sorted(bodies['participant'])})")
    return row.iloc[0].to_dict()


def bodies_command(args) -> int:
    from stabmargin.config import load_config
    from stabmargin.io.sheets import load_sheets
    from stabmargin.io.tables import write_csv_atomic
    from stabmargin.kinematics.segments import SegmentModel
    from stabmargin.study2.subject_bodies import participant_bodies

    cfg = load_config(args.config)
    people, _ = load_sheets(cfg["dataset"]["participants"], cfg["dataset"]["trials"],
                            cfg["dataset"]["root"])
    bodies = participant_bodies(Path(cfg["results_dir"]), people,
                                SegmentModel.from_yaml(cfg["segment_model"]).reference,
                                cfg["lateral"]["strategy_baseline_s"])
    write_csv_atomic(bodies, args.out)
    print(bodies.to_string(index=False))
    return 0


def combine_subjects(inputs, bodies_csv, out_dir, cfg) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Each participant's batches (checked against the model scaled to that participant) into
    ``fsr_points.csv`` (participant column first) and ``fsr_continuous.csv`` (participant,
    start_state, cbar, l_B_m, Hof, S, Pmid, Ppeak)."""
    from stabmargin.fsr.continuous import continuous_fsr
    from stabmargin.fsr.subjects import scaled_model
    from stabmargin.io.tables import write_all_or_nothing
    from stabmargin.study2.fsr_run import read_batches, split_timing

    bodies = pd.read_csv(bodies_csv)
    by_participant: dict[str, list] = {}
    for path in inputs:
        pid = Path(path).parent.name
        by_participant.setdefault(pid, []).append(path)
    points, tables = [], []
    for pid, paths in sorted(by_participant.items()):
        own = scaled_model(cfg, body_of(bodies_csv, pid), pid)
        df = read_batches(paths, own, ["condition", "start_state", "cbar", "bound"])
        points.append(df.assign(participant=pid))
        for rule, part in df.groupby("start_state", sort=False):
            rows = part.to_dict("records")
            for r in rows:
                r["success"] = str(r["success"]).lower() == "true"
            l_b = float(part["l_B_m"].dropna().iloc[0])
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always")
                cont = continuous_fsr(rows, l_b, cfg["fsr"]["continuous_step"],
                                      conditions=SUBJECT_CONDITIONS,
                                      interpolant=cfg["fsr"].get("continuous_interpolant", "pchip"))
            for w in caught:
                print(f"warning ({pid}, {rule}): {w.message}", file=sys.stderr)
            table = pd.DataFrame(cont)
            table.insert(0, "participant", pid)
            table.insert(1, "start_state", rule)
            table.insert(3, "l_B_m", l_b)
            tables.append(table)
    missing = sorted(set(bodies["participant"]) - set(by_participant))
    if missing:
        raise ValueError(f"subject-specific FSR: no batch of participant(s) {missing} of {bodies_csv}")
    df = pd.concat(points, ignore_index=True)
    df = df[["participant"] + [c for c in df.columns if c != "participant"]]
    result, timing = split_timing(df, ["participant", "condition", "start_state", "bound", "cbar"])
    out = Path(out_dir)
    continuous = pd.concat(tables, ignore_index=True)
    write_all_or_nothing({out / "fsr_points.csv": lambda tmp: result.to_csv(tmp, index=False),
                          out / "fsr_continuous.csv": lambda tmp: continuous.to_csv(tmp, index=False),
                          out / "fsr_timing.csv": lambda tmp: timing.to_csv(tmp, index=False)})
    ok = df["success"].astype(str).str.lower().eq("true")
    print(f"subject-specific FSR: {int(ok.sum())} of {len(df)} points converged, "
          f"{len(by_participant)} participants -> {out}")
    return result, continuous
