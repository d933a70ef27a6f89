"""``fsr`` subcommand: solve batches of FSR points into CSVs and combine them.

Usage (the lead wires ``add_parser``/``run`` into ``python -m stabmargin``)::

    stabmargin fsr tasks                                   # conditions and their points
    stabmargin fsr solve --condition S --out results/fsr/S.csv
    stabmargin fsr solve --condition S_left --cbar 1.25 --bound lower --out b.csv
    stabmargin fsr combine results/fsr/*.csv --out-dir results/fsr
    stabmargin fsr run --out-dir results/fsr --workers 2   # everything, then combine
"""
from __future__ import annotations

import argparse
import sys
import warnings
from pathlib import Path

import numpy as np
import pandas as pd

from stabmargin.fsr.rules import START_STATES

COLUMNS = ["condition", "category", "start_state", "terminal", "omega0_per_s", "cbar", "bound", "boundary_m", "hof_boundary_m", "l_B_m",
           "status", "success", "iterations", "objective", "max_violation", "defect_max",
           "wall_time_s", "winning_start", "starts_tried", "starts_converged", "converged_starts", "start_log",
           "rel_velocity_m_s", "tf_s", "t_switch_s", "worst_constraint", "model_hash", "note"]


def add_parser(subparsers, record=None) -> argparse.ArgumentParser:
    """Register ``fsr`` on an ``argparse`` subparsers object; returns the new parser.

    ``record``: the function that runs ``fsr record`` (recordings live in ``stabmargin.viz``,
    a layer above this one; ``cli`` passes ``viz.fsr_solutions.record_command``)."""
    ap = subparsers.add_parser("fsr", help="feasible stability regions (direct collocation)")
    sub = ap.add_subparsers(dest="fsr_command", required=True)
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("--config", default=None, help="model/solver YAML (config/ocp_model.yaml)")
    t = sub.add_parser("tasks", parents=[common], help="list the NLPs of the study")
    t.add_argument("--conditions", default=None)
    s = sub.add_parser("solve", parents=[common], help="solve one condition or batch to a CSV")
    s.add_argument("--condition", required=True, choices=["S", "S_left", "S_right", "Pmid", "Ppeak"])
    s.add_argument("--cbar", default=None, help="comma-separated subset of the cbar grid")
    s.add_argument("--bound", default=None, choices=["upper", "lower"])
    s.add_argument("--starts", type=int, default=None, help="starts per point (config default)")
    s.add_argument("--start-state", default=None, choices=START_STATES,
                   help="what the left foot may do at t0 when a double-support point releases it: "
                        "free (the thesis: velocities free), lift_only (only upward), foot_at_rest "
                        "(J qdot = 0); default fsr.start_state of the model file. No effect on "
                        "S_left/S_right, which start in single support")
    s.add_argument("--out", required=True)
    s.add_argument("--solutions-dir", default=None,
                   help="also store each converged solution (t, X, U) as .npz here, for recordings")
    trial_help = ("CSV of a counterbalance trial in model coordinates (from `fsr trial-guess`), "
                  "resampled to the mesh and tried as the first start of every point")
    s.add_argument("--trial-guess", default=None, help=trial_help)
    g = sub.add_parser("trial-guess", parents=[common],
                       help="a counterbalance trial in the model's coordinates (frontal-plane "
                            "joint angles, platform displacement) for --trial-guess")
    g.add_argument("--processed-dir", required=True,
                   help="the participant's folder written by `process` (points, timeseries, "
                        "outcomes, qc parquet files)")
    g.add_argument("--trial", required=True, help="trial name in the trials sheet")
    g.add_argument("--duration-s", type=float, default=1.0,
                   help="length of the window from the perturbation onset (default 1.0 s)")
    g.add_argument("--out", required=True)
    c = sub.add_parser("combine", parents=[common], help="batch CSVs -> fsr_points + continuous")
    c.add_argument("inputs", nargs="+")
    c.add_argument("--out-dir", required=True)
    s.add_argument("--bodies", default=None,
                   help="subject-specific FSR: bodies.csv of `fsr bodies`; the model is scaled to "
                        "--participant's body (stabmargin.fsr.subjects)")
    s.add_argument("--participant", default=None, help="with --bodies: whose body")
    from stabmargin.study2.fsr_subjects_run import add_parsers as add_subject_parsers
    add_subject_parsers(sub, common)
    sf = sub.add_parser("surface", parents=[common],
                        help="one chain of the time-resolved FSR: an anchor instant (P1 = Pmid, "
                             "P2 = Ppeak) solved as its condition, then the instants nearer it, "
                             "warm-started along t (fsr.surface in the model file)")
    sf.add_argument("--anchor", required=True, choices=["P1", "P2"])
    sf.add_argument("--start-state", default=None, choices=START_STATES,
                    help="start-state rule (default fsr.start_state of the model file)")
    sf.add_argument("--trial-guess", default=None, help=trial_help)
    sf.add_argument("--out", required=True, help="the chain's rows (CSV)")
    sc = sub.add_parser("surface-combine", parents=[common],
                        help="surface chain CSVs -> fsr_surface.csv (+ fsr_surface_timing.csv)")
    sc.add_argument("inputs", nargs="+")
    sc.add_argument("--out", required=True, help="fsr_surface.csv; the timing table beside it")
    rec = sub.add_parser("record", parents=[common], help="rerun recordings of stored solutions")
    rec.add_argument("solutions", nargs="*",
                     help=".npz files written by solve --solutions-dir, or folders of them")
    rec.add_argument("--continuous", required=True, help="fsr_continuous.csv (the boundary drawn)")
    rec.add_argument("--out-dir", required=True)
    rec.set_defaults(func=record)
    r = sub.add_parser("run", parents=[common], help="solve everything and combine")
    r.add_argument("--out-dir", required=True,
                   help="writes batches/all.csv, fsr_points.csv and fsr_continuous.csv here")
    r.add_argument("--workers", type=int, default=None,
                   help="processes; the warm-start chains (S, Pmid, Ppeak under each start-state "
                        "rule, each boundary of S_left and S_right) are handed out longest first "
                        "(default fsr.workers)")
    r.add_argument("--starts", type=int, default=None, help="starts per point (config default)")
    r.add_argument("--conditions", default=None, help="comma-separated subset of the conditions")
    r.add_argument("--start-states", default=None,
                   help="comma-separated start-state rules to solve, e.g. free,lift_only,foot_at_rest "
                        "(default fsr.start_state of the model file)")
    r.add_argument("--trial-guess", default=None, help=trial_help)
    ap.set_defaults(func=run)
    return ap


def _trial(path):
    if path is None:
        return None
    from stabmargin.study2.fsr_trial import read_trial_coordinates
    return read_trial_coordinates(path)


def _cfg(args):
    if args.fsr_command == "bodies":  # its --config is the workflow's
        return None
    from stabmargin.fsr.parameters import load_params
    return load_params(args.config).raw


SURFACE_COLUMNS = ["platform_time_s", "instant"] + COLUMNS


def write_rows(rows, path, columns=COLUMNS) -> pd.DataFrame:
    df = pd.DataFrame(rows)
    for col in columns:
        if col not in df:
            df[col] = pd.NA
    df = df[columns]
    from stabmargin.io.tables import write_csv_atomic
    write_csv_atomic(df, path)
    return df


def save_solution(path: Path, traj: dict, meta: dict) -> None:
    """Store one solution's node times, states and controls (and its row's identifiers)."""
    from stabmargin.io.tables import staged

    with staged(path) as tmp:
        with open(tmp, "wb") as fh:
            np.savez(fh, t=traj["t"], X=traj["X"], U=traj["U"],
                     **{k: np.asarray(v) for k, v in meta.items()})


def save_solutions(rows, out_dir: Path) -> None:
    """Store the trajectory of every converged row as ``<condition>[_<rule>]_<bound>_<cbar>.npz``
    (the start-state rule in the name for points that start in double support)."""
    out_dir.mkdir(parents=True, exist_ok=True)
    for r in rows:
        if "_trajectory" in r:
            rule = "" if r["start_state"] == "none" else f"_{r['start_state']}"
            name = f"{r['condition']}{rule}_{r['bound']}_{r['cbar']:.2f}.npz"
            save_solution(out_dir / name, r["_trajectory"],
                          {"condition": r["condition"], "start_state": r["start_state"],
                           "bound": r["bound"], "cbar": r["cbar"], "boundary_m": r["boundary_m"]})


def per_rule_points(df: pd.DataFrame, default_rule: str) -> pd.DataFrame:
    """One complete FSR table per start-state rule: the rule's double-support rows plus the
    single-support rows (S', S'': no rule applies, ``start_state`` "none" in a batch), repeated
    under every rule so that selecting a rule gives every condition."""
    ds = df[df["start_state"] != "none"]
    ss = df[df["start_state"] == "none"]
    rules = [r for r in START_STATES if r in set(ds["start_state"])] or [default_rule]
    tables = [pd.concat([ds[ds["start_state"] == r], ss.assign(start_state=r)]) for r in rules]
    out = pd.concat(tables, ignore_index=True)
    out["_rule"] = out["start_state"].map({r: i for i, r in enumerate(START_STATES)})
    out = out.sort_values(["_rule", "condition", "bound", "cbar"]).drop(columns="_rule")
    return out.reset_index(drop=True)


def combine(inputs, out_dir, cfg) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Concatenate batch CSVs into ``fsr_points.csv`` and write ``fsr_continuous.csv``, both with
    one complete table per start-state rule found in the batches (column ``start_state``)."""
    from stabmargin.fsr.continuous import continuous_fsr
    from stabmargin.fsr.sweep import start_state
    df = read_batches(inputs, cfg, ["condition", "start_state", "cbar", "bound"])
    df = per_rule_points(df, start_state(cfg))
    l_b = float(df["l_B_m"].dropna().iloc[0])
    tables = []
    for rule, part in df.groupby("start_state", sort=False):
        rows = part.to_dict("records")
        for r in rows:  # CSV round trip: booleans may come back as strings
            r["success"] = str(r["success"]).lower() == "true"
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            cont = continuous_fsr(rows, l_b, cfg["fsr"]["continuous_step"],
                                  interpolant=cfg["fsr"].get("continuous_interpolant", "pchip"))
        for w in caught:
            print(f"warning ({rule}): {w.message}", file=sys.stderr)
        cdf = pd.DataFrame({k: v for k, v in cont.items()})
        cdf.insert(0, "start_state", rule)
        cdf.insert(2, "l_B_m", l_b)
        tables.append(cdf)
    cdf = pd.concat(tables, ignore_index=True)
    # everything computed first, then all three renamed into place together
    from stabmargin.io.tables import write_all_or_nothing
    out = Path(out_dir)
    points, timing = split_timing(df)
    tables = {"fsr_points.csv": points, "fsr_continuous.csv": cdf,
              "fsr_start_states.csv": start_state_comparison(df), "fsr_timing.csv": timing}
    write_all_or_nothing({out / name: (lambda tmp, t=t: t.to_csv(tmp, index=False))
                          for name, t in tables.items()})
    return df, cdf


def read_batches(inputs, cfg, keys) -> pd.DataFrame:
    """Batch CSVs of one model file, concatenated: an empty batch, one written by an older
    version, one of another model (``model_hash``) or a point in two batches is an error."""
    from stabmargin.fsr.sweep import model_hash
    parts = []
    for path in inputs:
        part = pd.read_csv(path)
        if part.empty:
            raise ValueError(f"{path}: empty FSR batch (no point solved); solve it again")
        for col in ("start_state", "model_hash"):
            if col not in part:
                raise ValueError(f"{path}: batch without a {col} column (written by an older "
                                 "version); solve it again")
        parts.append(part.assign(_file=str(path)))
    df = pd.concat(parts, ignore_index=True)
    # every batch must come from this model file: a batch of another model never replaces a point
    expected = model_hash(cfg)
    alien = df[df["model_hash"] != expected]
    if len(alien):
        raise ValueError(f"{alien['_file'].iloc[0]}: FSR batch of another model (model_hash "
                         f"{alien['model_hash'].iloc[0]}, the model file {expected}); solve it "
                         "again with this model file")
    dup = df[df.duplicated(keys, keep=False)]
    if len(dup):
        r = dup.iloc[0]
        label = {"cbar": lambda v: f"c̄={v:g}", "platform_time_s": lambda v: f"t={v:g} s"}
        where = " ".join(label.get(k, str)(r[k]) for k in keys)
        raise ValueError(f"{', '.join(sorted(set(dup['_file'])))}: point {where} in more than "
                         "one batch")
    return df.drop(columns="_file")


def combine_surface(inputs, out, cfg) -> pd.DataFrame:
    """The surface chains' CSVs into ``fsr_surface.csv`` (long: start-state rule x instant x c̄,
    the diagnostics of ``fsr_points.csv``) and its wall times into ``fsr_surface_timing.csv``."""
    from stabmargin.io.tables import write_all_or_nothing
    keys = ["start_state", "platform_time_s", "cbar", "bound"]
    df = read_batches(inputs, cfg, keys)
    df = df.sort_values(keys).reset_index(drop=True)
    points, timing = split_timing(df, keys)
    out = Path(out)
    write_all_or_nothing({out: lambda tmp: points.to_csv(tmp, index=False),
                          out.with_name(out.stem + "_timing.csv"):
                              lambda tmp: timing.to_csv(tmp, index=False)})
    n_ok = int(df["success"].astype(str).str.lower().eq("true").sum())
    print(f"fsr surface: {n_ok} of {len(df)} points converged, "
          f"{df['platform_time_s'].nunique()} instants -> {out}")
    return points


TIMING_KEYS = ["condition", "start_state", "bound", "cbar"]


def split_timing(points: pd.DataFrame, keys=TIMING_KEYS) -> tuple[pd.DataFrame, pd.DataFrame]:
    """(result table, timing table): wall times differ between runs of the same code, so they
    live in ``fsr_timing.csv`` (the point's seconds and each start's) and the result keeps each
    start's name, IPOPT iterations and outcome; reruns then give identical result tables."""
    timing = points.reindex(columns=list(keys) + ["wall_time_s", "start_log"])
    result = points.drop(columns="wall_time_s", errors="ignore")
    result["start_log"] = [";".join(e.rpartition(":")[0] for e in log.split(";"))
                           if isinstance(log, str) and log else log
                           for log in timing["start_log"]]
    return result, timing


def start_state_comparison(points: pd.DataFrame) -> pd.DataFrame:
    """Every FSR point's boundary (ċ/ω0, cm) under each start-state rule beside Hof's, one row
    per condition × bound × c̄ (S'/S'' start in single support: the same under every rule);
    a failed point is blank, its status beside it."""
    rules = list(dict.fromkeys(points["start_state"]))
    keys = ["condition", "bound", "cbar"]
    base = points.drop_duplicates(keys)[keys + ["hof_boundary_m"]].copy()
    base["hof_cm"] = 100 * base.pop("hof_boundary_m")
    for rule in rules:
        part = points[points["start_state"] == rule].set_index(keys)
        base = base.join(100 * part["boundary_m"].rename(f"{rule}_cm"), on=keys)
        base = base.join(part["status"].rename(f"{rule}_status"), on=keys)
    return base.sort_values(keys).reset_index(drop=True)


def run(args) -> int:
    """Execute the parsed ``fsr`` command; returns a process exit code."""
    from stabmargin.fsr.sweep import (CONDITIONS, fsr_tasks, run_fsr, solve_condition,
                                      with_start_state)
    cfg = _cfg(args)
    cmd = args.fsr_command
    if cmd == "trial-guess":
        from stabmargin.study2.fsr_trial import trial_coordinates
        from stabmargin.study2.fsr_trial import write_trial_coordinates
        t, q = trial_coordinates(args.processed_dir, args.trial, args.duration_s)
        write_trial_coordinates(t, q, args.out)
        print(f"fsr trial-guess: {len(t)} samples over {t[-1]:.2f} s -> {args.out}")
        return 0
    if cmd == "tasks":
        conds = args.conditions.split(",") if args.conditions else CONDITIONS
        for c, cb, b in fsr_tasks(cfg, conds):
            print(f"{c}\t{cb:g}\t{b}")
        return 0
    if cmd == "bodies":
        from stabmargin.study2.fsr_subjects_run import bodies_command
        return bodies_command(args)
    if cmd == "subjects-combine":
        from stabmargin.study2.fsr_subjects_run import combine_subjects
        combine_subjects(args.inputs, args.bodies, args.out_dir, cfg)
        return 0
    if cmd == "solve":
        if (args.bodies is None) != (args.participant is None):
            raise ValueError("fsr solve: --bodies and --participant go together")
        if args.bodies:
            from stabmargin.fsr.subjects import scaled_model
            from stabmargin.study2.fsr_subjects_run import body_of
            cfg = scaled_model(cfg, body_of(args.bodies, args.participant), args.participant)
        cbars = [float(x) for x in args.cbar.split(",")] if args.cbar else None
        bounds = [args.bound] if args.bound else None
        if args.start_state:
            cfg = with_start_state(cfg, args.start_state)
        rows = solve_condition(args.condition, cfg, cbars, bounds, args.starts,
                               _trial(args.trial_guess))
        if args.solutions_dir:
            save_solutions(rows, Path(args.solutions_dir))
        df = write_rows(rows, args.out)
        print(df[["condition", "start_state", "cbar", "bound", "boundary_m", "hof_boundary_m", "status"]]
              .to_string(index=False))
        return 0 if all(r.get("success") for r in rows) else 3  # 3: some points failed
    if cmd == "surface":
        from stabmargin.fsr.surface import solve_surface_chain
        if args.start_state:
            cfg = with_start_state(cfg, args.start_state)
        rows = solve_surface_chain(cfg, args.anchor, _trial(args.trial_guess),
                                   log=lambda m: print(m, file=sys.stderr, flush=True))
        write_rows(rows, args.out, SURFACE_COLUMNS)
        n_ok = sum(bool(r["success"]) for r in rows)
        print(f"fsr surface {args.anchor}: {n_ok} of {len(rows)} points converged -> {args.out}")
        return 0
    if cmd == "surface-combine":
        combine_surface(args.inputs, args.out, cfg)
        return 0
    if cmd == "combine":
        df, _ = combine(args.inputs, args.out_dir, cfg)
        print(df[["condition", "start_state", "cbar", "bound", "boundary_m", "hof_boundary_m", "status"]]
              .to_string(index=False))
        return 0
    if cmd == "run":
        conds = args.conditions.split(",") if args.conditions else CONDITIONS
        rules = args.start_states.split(",") if args.start_states else None
        rows = run_fsr(cfg, conds, args.workers, n_starts=args.starts,
                       trial=_trial(args.trial_guess), start_states=rules)
        out = Path(args.out_dir)
        batch = out / "batches" / "all.csv"
        write_rows(rows, batch)
        df, _ = combine([batch], out, cfg)
        print(df[["condition", "start_state", "cbar", "bound", "boundary_m", "hof_boundary_m", "status",
                  "winning_start"]].to_string(index=False))
        return 0
    raise ValueError(cmd)
