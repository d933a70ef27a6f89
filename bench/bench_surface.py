"""Benchmark of the time-resolved FSR (timings are printed, never asserted).

The surface of one start-state rule — every ``fsr.surface.step_s`` from the onset to the end of
the deceleration (13 instants at 50 ms, P1 and P2 among them) x the 5 c̄ of
``fsr.cbar_perturbation`` — as the workflow solves it: one chain per anchor (P1, P2) on
``--workers`` processes (target < 2 min on 2 cores), with solves, converged points, IPOPT
iterations and the time per solve and per iteration measured in the same run.

Usage::

    PYTHONPATH=src python bench/bench_surface.py [--rule free] [--workers 2]
        [--override fsr.surface.step_s=0.05] [--out bench/results/bench_surface.json]
"""
from __future__ import annotations

import argparse
import json
import multiprocessing as mp
import time
from pathlib import Path


def _chain(args):
    cfg, anchor = args
    from stabmargin.fsr.surface import solve_surface_chain
    t0 = time.perf_counter()
    rows = solve_surface_chain(cfg, anchor, log=lambda m: None)
    return anchor, rows, time.perf_counter() - t0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--config", default=None, help="model file (default config/ocp_model.yaml)")
    ap.add_argument("--override", action="append", default=[], metavar="KEY=VALUE")
    ap.add_argument("--rule", default="free")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--out", default="bench/results/bench_surface.json")
    a = ap.parse_args(argv)
    import yaml
    from stabmargin.fsr.conditions import surface_instants
    from stabmargin.fsr.parameters import read_model_config
    from stabmargin.fsr.sweep import with_start_state
    overrides = {k: yaml.safe_load(v) for k, v in (o.split("=", 1) for o in a.override)}
    cfg = with_start_state(read_model_config(a.config, overrides), a.rule)
    jobs = [(cfg, anchor) for anchor in ("P2", "P1")]   # the longer chain first
    t0 = time.perf_counter()
    with mp.get_context("fork").Pool(min(a.workers, len(jobs))) as pool:
        out = pool.map(_chain, jobs, chunksize=1)
    wall = time.perf_counter() - t0
    rows = [r for _, chain_rows, _ in out for r in chain_rows]
    from bench_fsr import iteration_cost
    its, t_its = iteration_cost(rows)
    solves = sum(int(r.get("starts_tried", 0)) for r in rows)
    ok = sum(bool(r.get("success")) for r in rows)
    n_t = len(surface_instants(cfg))
    n_c = len(cfg["fsr"]["cbar_perturbation"])
    chains = ", ".join(f"{anchor} {len({r['platform_time_s'] for r in rr})} instants {t:.1f} s"
                       for anchor, rr, t in out)
    print(f"[fsr surface {a.rule}] {n_t} instants x {n_c} c̄ = {len(rows)} points, {solves} "
          f"solves, {ok} converged; wall {wall:.1f} s on {a.workers} workers (target < 120 s); "
          f"chains: {chains}; {its} IPOPT iterations, {1000 * t_its / max(its, 1):.1f} ms per "
          f"iteration, {t_its / max(solves, 1):.2f} s per solve")
    res = {"rule": a.rule, "instants": n_t, "cbar": n_c, "points": len(rows), "solves": solves,
           "converged": ok, "wall_s": wall, "iterations": its, "solver_s": t_its,
           "ms_per_iteration": 1000 * t_its / max(its, 1),
           "chains_s": {anchor: t for anchor, _, t in out}}
    Path(a.out).parent.mkdir(parents=True, exist_ok=True)
    Path(a.out).write_text(json.dumps(res, indent=2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
