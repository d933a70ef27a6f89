"""Benchmarks of the FSR core (timings are printed, never asserted).

1. The whole FSR: 27 NLPs x N starts on W worker processes with the start-state rule ``free``
   (target < 30 s for 3 starts, 2 cores), printed beside the milliseconds per IPOPT iteration
   measured in the same run; then the same for all three start-state rules together.
2. One NLP solved three ways from the same initial guess: IPOPT with CasADi's exact derivatives,
   IPOPT with finite-difference derivatives (forward differences of the constraint Jacobian and
   objective gradient, limited-memory BFGS Hessian) and thesis-style (finite differences with an
   SQP, scipy SLSQP). The gain from exact derivatives (IPOPT FD / IPOPT exact) and the gain from
   the solver (SLSQP FD / IPOPT FD) are reported apart. Baselines are capped; a capped or failed
   baseline makes its ratio a lower bound.

Usage::

    PYTHONPATH=src python bench/bench_fsr.py [--starts 3] [--workers 2] [--cap-s 600]
        [--override joints.hip.peak_torque_Nm_per_kg.positive=1.8]
        [--skip-fsr] [--skip-all-rules] [--skip-baseline] [--out bench/results/bench_fsr.json]
"""
from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np
from scipy.optimize import minimize

RULES = ("free", "lift_only", "foot_at_rest")


def iteration_cost(rows) -> tuple[int, float]:
    """(IPOPT iterations, seconds) summed over every start of every point (``start_log``)."""
    its, secs = 0, 0.0
    for r in rows:
        for entry in filter(None, str(r.get("start_log") or "").split(";")):
            *_, it, _ok, t = entry.split(":")
            its, secs = its + max(int(it), 0), secs + float(t)
    return its, secs


def bench_fsr(cfg, starts, workers, rules, target_s=None, out_dir=None):
    from stabmargin.fsr.sweep import fsr_tasks, run_fsr
    t0 = time.perf_counter()
    rows = run_fsr(cfg, workers=workers, n_starts=starts, start_states=list(rules))
    wall = time.perf_counter() - t0
    if out_dir:  # keep the table the timing was measured on
        from stabmargin.study2.fsr_run import combine, write_rows
        name = "_".join(rules)
        write_rows(rows, Path(out_dir) / name / "batches" / "bench.csv")
        combine([Path(out_dir) / name / "batches" / "bench.csv"], Path(out_dir) / name, cfg)
    nlp = [r for r in rows if r["status"] != "defined"]
    ok = sum(bool(r.get("success")) for r in nlp)
    solves = sum(int(r.get("starts_tried", 0)) for r in nlp)
    t_ok = sum(float(r.get("wall_time_s", 0)) for r in nlp if r.get("success"))
    t_failed = sum(float(r.get("wall_time_s", 0)) for r in nlp if not r.get("success"))
    its, t_its = iteration_cost(nlp)
    target = f" (target < {target_s:g} s)" if target_s else ""
    print(f"[fsr {'+'.join(rules)}] {len(nlp)} NLP points ({len(fsr_tasks(cfg))} per rule; "
          f"S'/S'' solved once for all rules), {solves} solves, {ok} converged, "
          f"wall {wall:.1f} s on {workers} workers{target}; solver time in converged points "
          f"{t_ok:.0f} s, in failed points {t_failed:.0f} s; {its} IPOPT iterations at "
          f"{1000 * t_its / max(its, 1):.1f} ms each (measured in this run, {workers} workers busy)")
    return dict(rules=list(rules), points=len(nlp), solves=solves, converged=ok, wall_s=wall,
                workers=workers, starts=starts, point_time_converged_s=t_ok,
                point_time_failed_s=t_failed, iterations=its,
                ms_per_iteration=1000 * t_its / max(its, 1))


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


def _finite_difference_ipopt(ocp, max_iter, cap_s):
    """IPOPT on the same NLP, but with CasADi's derivatives replaced by finite differences:
    the NLP functions are wrapped with AD disabled (forward differences, sparsity-seeded), and
    the Hessian is IPOPT's limited-memory BFGS."""
    import casadi as ca
    fd = {"enable_fd": True, "enable_forward": False, "enable_reverse": False,
          "enable_jacobian": False, "fd_method": "forward"}
    fg = ca.Function("fg", [ocp.nlp["x"], ocp.nlp["p"]], [ocp.nlp["f"], ocp.nlp["g"]])
    # a Callback-free way to hide the SX graph from AD: an MX function of a copy with AD off
    w, par = ca.MX.sym("w", ocp.nw), ca.MX.sym("p", ocp.nlp["p"].numel())
    fg_fd = ca.Function("fg_fd", [w, par], fg.call([w, par], True, False), fd)
    f, g = fg_fd(w, par)
    ip = dict(ocp.cfg.get("ipopt", {}))
    ip.update(hessian_approximation="limited-memory", max_iter=max_iter, max_wall_time=cap_s,
              print_level=0)
    return ca.nlpsol("fsr_fd", "ipopt", {"x": w, "p": par, "f": f, "g": g},
                     {"ipopt": ip, "print_time": False})


def bench_baseline(cfg, cap_s, condition="S_right", cbar=1.0):
    """IPOPT exact vs IPOPT finite differences vs SLSQP finite differences on one NLP."""
    from stabmargin.fsr import guesses as G
    from stabmargin.fsr.collocation import CollocationOCP
    from stabmargin.fsr.conditions import make_condition
    from stabmargin.fsr.model import Model
    from stabmargin.fsr.parameters import params_from_dict
    model = Model(params_from_dict(cfg))
    ocp = CollocationOCP(model, make_condition(condition, cfg), cfg["ocp"])
    q_ref = G.reference_configuration(model, cbar, ocp.cond.initial_contact)
    w0 = np.clip(G.interpolation_guess(ocp, q_ref), ocp.lbw, ocp.ubw)
    sol = ocp.solve(w0, q_ref, 1.0, "interp")
    t_ipopt = sol.wall_time_s
    print(f"[nlp] {condition} cbar={cbar}: {ocp.nw} variables, {len(ocp.lbg)} constraints; "
          f"IPOPT exact derivatives {sol.status} in {t_ipopt:.2f} s, {sol.iterations} it, "
          f"obj {sol.objective:.5f}")
    par = np.concatenate([q_ref, [1.0]])
    out = dict(ipopt_s=t_ipopt, ipopt_status=sol.status, ipopt_iterations=sol.iterations)

    # exact first derivatives, limited-memory Hessian: separates the Hessian's share
    import casadi as ca
    ip = dict(ocp.cfg.get("ipopt", {}))
    ip.update(hessian_approximation="limited-memory", max_iter=3000, max_wall_time=cap_s,
              print_level=0)
    lbfgs = ca.nlpsol("fsr_lbfgs", "ipopt", ocp.nlp, {"ipopt": ip, "print_time": False})
    t0 = time.perf_counter()
    r = lbfgs(x0=w0, p=par, lbx=ocp.lbw, ubx=ocp.ubw, lbg=ocp.lbg, ubg=ocp.ubg)
    t_lbfgs = time.perf_counter() - t0
    st = lbfgs.stats()
    print(f"[nlp] IPOPT exact gradients + L-BFGS Hessian: {st['return_status']} after "
          f"{t_lbfgs:.1f} s, {st.get('iter_count')} it, obj {float(r['f']):.5f}; "
          f"{t_lbfgs / t_ipopt:.0f}x the exact-Hessian solve")
    out.update(ipopt_lbfgs_s=t_lbfgs, ipopt_lbfgs_status=st["return_status"])

    solver = _finite_difference_ipopt(ocp, 3000, cap_s)
    t0 = time.perf_counter()
    r = solver(x0=w0, p=par, lbx=ocp.lbw, ubx=ocp.ubw, lbg=ocp.lbg, ubg=ocp.ubg)
    t_fd = time.perf_counter() - t0
    st = solver.stats()
    fd_status, fd_it = st["return_status"], int(st.get("iter_count", -1))
    w_fd = np.asarray(r["x"]).ravel()
    fd_ok = fd_status == "Solve_Succeeded"
    fd_bound = "" if fd_ok else " (lower bound: did not converge)"
    print(f"[nlp] IPOPT + finite differences + L-BFGS: {fd_status} after {t_fd:.1f} s, {fd_it} it, "
          f"obj {float(r['f']):.5f}, max violation {ocp.max_violation(w_fd, par):.2e}; "
          f"gain from exact derivatives {t_fd / t_ipopt:.0f}x{fd_bound}")
    out.update(ipopt_fd_s=t_fd, ipopt_fd_status=fd_status, ipopt_fd_iterations=fd_it,
               derivative_gain=t_fd / t_ipopt, derivative_gain_is_lower_bound=not fd_ok)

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
    bound = "" if status == "converged" and fd_ok else " (lower bound: a side did not converge)"
    print(f"[nlp] SLSQP + finite differences: {status} after {t_base:.1f} s, {state['it']} it, "
          f"max violation {viol:.2e}; gain from the solver (SLSQP FD / IPOPT FD) "
          f"{t_base / t_fd:.1f}x{bound}; both together {t_base / t_ipopt:.0f}x (target >= 1000x)")
    out.update(baseline_s=t_base, baseline_status=status, baseline_iterations=state["it"],
               solver_gain=t_base / t_fd, ratio=t_base / t_ipopt,
               ratio_is_lower_bound=status != "converged", cap_s=cap_s)
    return out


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
    ap.add_argument("--skip-all-rules", action="store_true")
    ap.add_argument("--skip-baseline", action="store_true")
    ap.add_argument("--out", default="bench/results/bench_fsr.json")
    ap.add_argument("--fsr-out-dir", default="bench/results/fsr")
    a = ap.parse_args(argv)
    import yaml
    from stabmargin.fsr.parameters import read_model_config
    overrides = {k: yaml.safe_load(v) for k, v in (o.split("=", 1) for o in a.override)}
    cfg = read_model_config(a.config, overrides)
    res = {}
    if not a.skip_fsr:
        res["fsr"] = bench_fsr(cfg, a.starts, a.workers, ("free",), 30.0, a.fsr_out_dir)
    if not a.skip_all_rules:
        res["fsr_all_rules"] = bench_fsr(cfg, a.starts, a.workers, RULES, None, a.fsr_out_dir)
    if not a.skip_baseline:
        res["baseline"] = bench_baseline(cfg, a.cap_s)
    Path(a.out).parent.mkdir(parents=True, exist_ok=True)
    Path(a.out).write_text(json.dumps(res, indent=2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
