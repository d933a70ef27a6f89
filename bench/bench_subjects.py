"""Benchmark of the subject-specific FSR (timings are printed, never asserted).

S, Pmid and Ppeak of the six-body model scaled to each of 10 participants (the bundled cohort's
bodies: height, mass, trochanteric height; BoS width = ankle distance + one foot width; ω0 by
the lateral analysis's leg-factor rule), one start-state rule, as the workflow solves them: one
job per participant x condition on ``--workers`` processes (target < 3 min on 2 cores), with
solves, converged points and the time per solve measured in the same run.

Usage::

    PYTHONPATH=src python bench/bench_subjects.py [--rule free] [--workers 2] [--participants 10]
"""
from __future__ import annotations

import argparse
import json
import multiprocessing as mp
import time
from pathlib import Path

import numpy as np


def cohort_bodies(n: int) -> list[tuple[str, dict]]:
    """(participant, body) of the bundled cohort's first ``n`` participants."""
    import yaml
    from stabmargin.cohort.design import build
    from stabmargin.config import checkout_file
    cfg = yaml.safe_load(checkout_file("config/cohort.yaml").read_text())
    people, _ = build(cfg, n)
    out = []
    for p in people:
        b = p.body
        troch_m = b.trochanteric_height_m
        foot_m = b.length("foot_width")
        out.append((p.pid, {"height_m": b.height_m, "mass_kg": b.mass_kg,
                            "trochanteric_height_m": troch_m,
                            "bos_width_m": b.stance_width_m + foot_m,
                            "omega0_per_s": float(np.sqrt(9.81 / (1.34 * troch_m)))}))
    return out


def _job(args):
    cfg, pid, body, condition = args
    from stabmargin.fsr.subjects import scaled_model
    from stabmargin.fsr.sweep import solve_condition
    t0 = time.perf_counter()
    rows = solve_condition(condition, scaled_model(cfg, body, pid))
    return pid, condition, rows, time.perf_counter() - t0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--config", default=None, help="model file (default config/ocp_model.yaml)")
    ap.add_argument("--rule", default="free")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--participants", type=int, default=10)
    ap.add_argument("--out", default="bench/results/bench_subjects.json")
    a = ap.parse_args(argv)
    from stabmargin.fsr.parameters import read_model_config
    from stabmargin.fsr.sweep import with_start_state
    cfg = with_start_state(read_model_config(a.config), a.rule)
    jobs = [(cfg, pid, body, c) for pid, body in cohort_bodies(a.participants)
            for c in ("Pmid", "Ppeak", "S")]
    t0 = time.perf_counter()
    with mp.get_context("fork").Pool(a.workers) as pool:
        out = pool.map(_job, jobs, chunksize=1)
    wall = time.perf_counter() - t0
    rows = [r for *_, rr, _ in out for r in rr if r["status"] != "defined"]
    from bench_fsr import iteration_cost
    its, t_its = iteration_cost(rows)
    solves = sum(int(r.get("starts_tried", 0)) for r in rows)
    ok = sum(bool(r.get("success")) for r in rows)
    print(f"[fsr subject-specific {a.rule}] {a.participants} participants x S, Pmid, Ppeak = "
          f"{len(jobs)} jobs, {len(rows)} points, {solves} solves, {ok} converged; wall "
          f"{wall:.1f} s on {a.workers} workers (target < 180 s); {its} IPOPT iterations, "
          f"{1000 * t_its / max(its, 1):.1f} ms per iteration, {t_its / max(solves, 1):.2f} s per "
          f"solve; slowest job {max(t for *_, t in out):.1f} s")
    Path(a.out).parent.mkdir(parents=True, exist_ok=True)
    Path(a.out).write_text(json.dumps({"rule": a.rule, "participants": a.participants,
                                       "jobs": len(jobs), "points": len(rows), "solves": solves,
                                       "converged": ok, "wall_s": wall, "iterations": its,
                                       "solver_s": t_its}, indent=2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
