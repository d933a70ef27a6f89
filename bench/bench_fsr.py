"""Benchmarks of the FSR core (timings are printed, never asserted).

1. The whole FSR: 27 NLPs x N starts on W worker processes (target < 60 s for 3 starts, 2 cores).
2. One NLP solved thesis-style -- finite-difference gradients with an SQP (scipy SLSQP) --
   against CasADi exact derivatives + IPOPT, same problem and initial guess, as a speed ratio
   (target >= 1000x). The baseline is capped; if it does not finish, the ratio is a lower bound.

Usage::

    PYTHONPATH=src python bench/bench_fsr.py [--starts 3] [--workers 2] [--cap-s 600]
        [--override joints.hip.peak_torque_Nm_per_kg.positive=1.8]
        [--skip-fsr] [--skip-baseline] [--out bench/results/bench_fsr.json]
"""
from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np
from scipy.optimize import minimize


def bench_fsr(cfg, starts, workers, out_dir=None):
    from stabmargin.ocp.fsr import fsr_tasks, run_fsr
    t0 = time.perf_counter()
    rows = run_fsr(cfg, workers=workers, n_starts=starts)
    wall = time.perf_counter() - t0
    if out_dir:  # keep the table the timing was measured on
        from stabmargin.ocp.cli import combine, write_rows
        write_rows(rows, Path(out_dir) / "batches" / "bench.csv")
        combine([Path(out_dir) / "batches" / "bench.csv"], out_dir, cfg)
    nlp = [r for r in rows if r["status"] != "defined"]
    ok = sum(bool(r.get("success")) for r in nlp)
    solves = sum(int(r.get("starts_tried", 0)) for r in nlp)
    t_ok = sum(float(r.get("wall_time_s", 0)) for r in nlp if r.get("success"))
    t_failed = sum(float(r.get("wall_time_s", 0)) for r in nlp if not r.get("success"))
    print(f"[fsr] {len(nlp)} NLP points (expected {len(fsr_tasks(cfg))}), {solves} solves, "
          f"{ok} converged, wall {wall:.1f} s on {workers} workers (target < 60 s); "
          f"solver time in converged points {t_ok:.0f} s, in failed points {t_failed:.0f} s")
    return dict(points=len(nlp), solves=solves, converged=ok, wall_s=wall, workers=workers,
                starts=starts, point_time_converged_s=t_ok, point_time_failed_s=t_failed)


def _scipy_problem(ocp, par):
    import casadi as ca
    f = ca.Function("f", [ocp.nlp["x"], ocp.nlp["p"]], [ocp.nlp["f"]])
    g = ocp.f_g
    eq = ocp.lbg == ocp.ubg
    lo = ~eq & np.isfinite(ocp.lbg)
    hi = ~eq & np.isfinite(ocp.ubg)
    fun = lambda w: float(f(w, par))
    geq = lambda w: np.asarray(g(w, par)).ravel()[eq] - ocp.lbg[eq]
    gin = lambda w: np.concatenate([np.asarray(g(w, par)).ravel()[lo] - ocp.lbg[lo],
                                    ocp.ubg[hi] - np.asarray(g(w, par)).ravel()[hi]])
    bounds = [(a if np.isfinite(a) else None, b if np.isfinite(b) else None)
              for a, b in zip(ocp.lbw, ocp.ubw)]
    return fun, geq, gin, bounds


def bench_baseline(cfg, cap_s, condition="S_right", cbar=1.0):
    """SLSQP + 2-point finite differences vs IPOPT + exact derivatives on one NLP."""
    from stabmargin.ocp import guesses as G
    from stabmargin.ocp.collocation import CollocationOCP
    from stabmargin.ocp.conditions import make_condition
    from stabmargin.ocp.model import Model, params_from_dict
    model = Model(params_from_dict(cfg))
    ocp = CollocationOCP(model, make_condition(condition, cfg), cfg["ocp"])
    q_ref = G.reference_configuration(model, cbar, ocp.cond.initial_contact)
    w0 = np.clip(G.interpolation_guess(ocp, q_ref), ocp.lbw, ocp.ubw)
    sol = ocp.solve(w0, q_ref, 1.0, "interp")
    t_ipopt = sol.wall_time_s
    print(f"[nlp] {condition} cbar={cbar}: {ocp.nw} variables, {len(ocp.lbg)} constraints; "
          f"IPOPT {sol.status} in {t_ipopt:.2f} s, {sol.iterations} it, obj {sol.objective:.5f}")
    par = np.concatenate([q_ref, [1.0]])
    fun, geq, gin, bounds = _scipy_problem(ocp, par)
    state = dict(t0=time.perf_counter(), it=0, capped=False)

    def stop(_xk):
        state["it"] += 1
        if time.perf_counter() - state["t0"] > cap_s:
            state["capped"] = True
            raise StopIteration

    try:
        r = minimize(fun, w0, method="SLSQP", jac=None, bounds=bounds, callback=stop,
                     constraints=[{"type": "eq", "fun": geq}, {"type": "ineq", "fun": gin}],
                     options={"maxiter": 100000, "ftol": 1e-8})
        status, w = ("converged" if r.success else f"failed: {r.message}"), r.x
    except StopIteration:  # older SciPy propagates it
        status, w = "capped", None
    t_base = time.perf_counter() - state["t0"]
    if state["capped"]:
        status = "capped"
    viol = ocp.max_violation(w, par) if w is not None else float("nan")
    bound = "" if status == "converged" else " (lower bound: baseline did not converge)"
    ratio = t_base / t_ipopt
    print(f"[nlp] SLSQP + finite differences: {status} after {t_base:.1f} s, {state['it']} it, "
          f"max violation {viol:.2e}; speed ratio {ratio:.0f}x{bound} (target >= 1000x)")
    return dict(ipopt_s=t_ipopt, ipopt_status=sol.status, baseline_s=t_base,
                baseline_status=status, baseline_iterations=state["it"], ratio=ratio,
                ratio_is_lower_bound=status != "converged", cap_s=cap_s)


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--config", default=None, help="model file (default config/ocp_model.yaml)")
    ap.add_argument("--override", action="append", default=[], metavar="KEY=VALUE",
                    help="dotted-path change of the model file, e.g. "
                         "joints.hip.peak_torque_Nm_per_kg.positive=1.8 (repeatable)")
    ap.add_argument("--starts", type=int, default=3)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--cap-s", type=float, default=600.0)
    ap.add_argument("--skip-fsr", action="store_true")
    ap.add_argument("--skip-baseline", action="store_true")
    ap.add_argument("--out", default="bench/results/bench_fsr.json")
    ap.add_argument("--fsr-out-dir", default="bench/results/fsr")
    a = ap.parse_args(argv)
    import yaml
    from stabmargin.ocp.model import read_model_config
    overrides = {k: yaml.safe_load(v) for k, v in (o.split("=", 1) for o in a.override)}
    cfg = read_model_config(a.config, overrides)
    res = {}
    if not a.skip_fsr:
        res["fsr"] = bench_fsr(cfg, a.starts, a.workers, a.fsr_out_dir)
    if not a.skip_baseline:
        res["baseline"] = bench_baseline(cfg, a.cap_s)
    Path(a.out).parent.mkdir(parents=True, exist_ok=True)
    Path(a.out).write_text(json.dumps(res, indent=2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
