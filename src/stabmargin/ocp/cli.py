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

import pandas as pd

COLUMNS = ["condition", "category", "cbar", "bound", "boundary_m", "hof_boundary_m", "l_B_m",
           "status", "success", "iterations", "objective", "max_violation", "defect_max",
           "wall_time_s", "winning_start", "starts_tried", "starts_converged", "converged_starts",
           "rel_velocity_m_s", "tf_s", "t_switch_s", "note"]


def add_parser(subparsers) -> argparse.ArgumentParser:
    """Register ``fsr`` on an ``argparse`` subparsers object; returns the new parser."""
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
    s.add_argument("--out", required=True)
    s.add_argument("--solutions-dir", default=None,
                   help="also store each converged solution (t, X, U) as .npz here, for recordings")
    trial_help = ("CSV of a counterbalance trial in model coordinates (from `fsr trial-guess`), "
                  "resampled to the mesh and tried as the first start of every point")
    s.add_argument("--trial-guess", default=None, help=trial_help)
    g = sub.add_parser("trial-guess", parents=[common],
                       help="a counterbalance trial in the model's coordinates (frontal-plane "
                            "joint angles, platform displacement) for --trial-guess")
    g.add_argument("--study-config", required=True, help="the workflow's config.yaml")
    g.add_argument("--participant", required=True)
    g.add_argument("--trial", required=True, help="trial name in the trials sheet")
    g.add_argument("--duration-s", type=float, default=1.0,
                   help="length of the window from the perturbation onset (default 1.0 s)")
    g.add_argument("--out", required=True)
    c = sub.add_parser("combine", parents=[common], help="batch CSVs -> fsr_points + continuous")
    c.add_argument("inputs", nargs="+")
    c.add_argument("--out-dir", required=True)
    rec = sub.add_parser("record", parents=[common], help="rerun recordings of stored solutions")
    rec.add_argument("solutions", nargs="*",
                     help=".npz files written by solve --solutions-dir, or folders of them")
    rec.add_argument("--continuous", required=True, help="fsr_continuous.csv (the boundary drawn)")
    rec.add_argument("--out-dir", required=True)
    r = sub.add_parser("run", parents=[common], help="solve everything and combine")
    r.add_argument("--out-dir", required=True,
                   help="writes batches/all.csv, fsr_points.csv and fsr_continuous.csv here")
    r.add_argument("--workers", type=int, default=None,
                   help="processes; the seven warm-start chains (S, Pmid, Ppeak, each boundary of "
                        "S_left and S_right) are handed out longest first (default fsr.workers)")
    r.add_argument("--starts", type=int, default=None, help="starts per point (config default)")
    r.add_argument("--conditions", default=None, help="comma-separated subset of the conditions")
    r.add_argument("--trial-guess", default=None, help=trial_help)
    ap.set_defaults(func=run)
    return ap


def _trial(path):
    if path is None:
        return None
    from .trial_guess import read_trial_coordinates
    return read_trial_coordinates(path)


def _cfg(args):
    from .model import load_params
    return load_params(args.config).raw


def write_rows(rows, path) -> pd.DataFrame:
    df = pd.DataFrame(rows)
    for col in COLUMNS:
        if col not in df:
            df[col] = pd.NA
    df = df[COLUMNS]
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    df.to_csv(path, index=False)
    return df


def save_solutions(rows, out_dir: Path) -> None:
    """Store the trajectory of every converged row as ``<condition>_<bound>_<cbar>.npz``."""
    from .recordings import save_solution

    out_dir.mkdir(parents=True, exist_ok=True)
    for r in rows:
        if "_trajectory" in r:
            name = f"{r['condition']}_{r['bound']}_{r['cbar']:.2f}.npz"
            save_solution(out_dir / name, r["_trajectory"],
                          {"condition": r["condition"], "bound": r["bound"], "cbar": r["cbar"],
                           "boundary_m": r["boundary_m"]})


def combine(inputs, out_dir, cfg) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Concatenate batch CSVs into ``fsr_points.csv`` and write ``fsr_continuous.csv``."""
    from .fsr import continuous_fsr
    df = pd.concat([pd.read_csv(p) for p in inputs], ignore_index=True)
    df = df.drop_duplicates(["condition", "cbar", "bound"], keep="last")
    df = df.sort_values(["condition", "bound", "cbar"]).reset_index(drop=True)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    df.to_csv(out / "fsr_points.csv", index=False)
    rows = df.to_dict("records")
    for r in rows:  # CSV round trip: booleans may come back as strings
        r["success"] = str(r["success"]).lower() == "true"
    l_b = float(df["l_B_m"].dropna().iloc[0])
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        cont = continuous_fsr(rows, l_b, cfg["fsr"]["continuous_step"])
    for w in caught:
        print(f"warning: {w.message}", file=sys.stderr)
    cdf = pd.DataFrame({k: v for k, v in cont.items()})
    cdf.insert(1, "l_B_m", l_b)
    cdf.to_csv(out / "fsr_continuous.csv", index=False)
    return df, cdf


def run(args) -> int:
    """Execute the parsed ``fsr`` command; returns a process exit code."""
    from .fsr import CONDITIONS, fsr_tasks, run_fsr, solve_condition
    cfg = _cfg(args)
    cmd = args.fsr_command
    if cmd == "trial-guess":
        from .trial_study import trial_coordinates
        from .trial_guess import write_trial_coordinates
        t, q = trial_coordinates(args.study_config, args.participant, args.trial, args.duration_s)
        write_trial_coordinates(t, q, args.out)
        print(f"fsr trial-guess: {len(t)} samples over {t[-1]:.2f} s -> {args.out}")
        return 0
    if cmd == "tasks":
        conds = args.conditions.split(",") if args.conditions else CONDITIONS
        for c, cb, b in fsr_tasks(cfg, conds):
            print(f"{c}\t{cb:g}\t{b}")
        return 0
    if cmd == "solve":
        cbars = [float(x) for x in args.cbar.split(",")] if args.cbar else None
        bounds = [args.bound] if args.bound else None
        rows = solve_condition(args.condition, cfg, cbars, bounds, args.starts,
                               _trial(args.trial_guess))
        if args.solutions_dir:
            save_solutions(rows, Path(args.solutions_dir))
        df = write_rows(rows, args.out)
        print(df[["condition", "cbar", "bound", "boundary_m", "hof_boundary_m", "status"]]
              .to_string(index=False))
        return 0 if all(r.get("success") for r in rows) else 3  # 3: some points failed
    if cmd == "record":
        from ..atomic import write_json_atomic
        from .model import Model, params_from_dict
        from .recordings import record_solutions

        out = Path(args.out_dir)
        files = [f for p in map(Path, args.solutions) for f in (sorted(p.glob("*.npz")) if p.is_dir() else [p])]
        index = record_solutions(Model(params_from_dict(cfg)), files,
                                 pd.read_csv(args.continuous), out)
        write_json_atomic({"recordings": index}, out / "index.json")
        print(f"fsr record: {len(index)} recordings -> {out}")
        return 0
    if cmd == "combine":
        df, _ = combine(args.inputs, args.out_dir, cfg)
        print(df[["condition", "cbar", "bound", "boundary_m", "hof_boundary_m", "status"]]
              .to_string(index=False))
        return 0
    if cmd == "run":
        conds = args.conditions.split(",") if args.conditions else CONDITIONS
        rows = run_fsr(cfg, conds, args.workers, n_starts=args.starts,
                       trial=_trial(args.trial_guess))
        out = Path(args.out_dir)
        batch = out / "batches" / "all.csv"
        write_rows(rows, batch)
        df, _ = combine([batch], out, cfg)
        print(df[["condition", "cbar", "bound", "boundary_m", "hof_boundary_m", "status",
                  "winning_start"]].to_string(index=False))
        return 0
    raise ValueError(cmd)
