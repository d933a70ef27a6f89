"""Feasible stability regions over conditions x cbar x bound, Hof's FSR, continuous FSR.

Boundaries are reported as the extrapolated velocity ``(cdot - pdot_x)(t0) / omega0`` in metres,
negative = rightward. ``bound="upper"`` is the most rightward velocity that can still be stopped
(beta = +1); ``"lower"`` (S', S'' only) the least rightward one that avoids a fall to the left
(beta = -1). For S-type points with 0 <= cbar <= 1 the lower boundary is 0 by definition (rows
with status ``defined``).
"""
from __future__ import annotations

import multiprocessing as mp
import time
import warnings

import numpy as np
from scipy.interpolate import CubicSpline, interp1d

from . import guesses as G
from .collocation import CollocationOCP
from .conditions import make_condition
from .model import Model, params_from_dict
from .verify import explicit_defects

CONDITIONS = ("S", "S_left", "S_right", "Pmid", "Ppeak")
START_ORDER = ("neighbour", "interp", "sim", "interp_short", "sim_short")
DEFECT_TOL = 1e-6


def fsr_tasks(cfg: dict, conditions=CONDITIONS) -> list[tuple[str, float, str]]:
    """All (condition, cbar, bound) NLPs of the study (27 with the default grids)."""
    f = cfg["fsr"]
    tasks = []
    for c in conditions:
        if c in ("S_left", "S_right"):
            tasks += [(c, cb, b) for b in ("upper", "lower") for cb in f["cbar_single"]]
        else:
            grid = f["cbar_S"] if c == "S" else f["cbar_perturbation"]
            tasks += [(c, cb, "upper") for cb in grid]
    return tasks


def hof_boundary(cbar, l_b_m: float, bound: str = "upper"):
    """Hof (2005) FSR: the xCoM just reaches the right (upper) or left (lower) BoS boundary, m."""
    cbar = np.asarray(cbar, float)
    return -cbar * l_b_m if bound == "upper" else (1.0 - cbar) * l_b_m


def _guess(ocp, name, q_ref, prev, trial):
    if name == "neighbour":
        return None if prev is None else G.neighbour_guess(ocp, prev, q_ref)
    if name == "trial":
        return trial
    tf = 0.6 if name.endswith("short") else 1.0
    if name.startswith("interp"):
        return G.interpolation_guess(ocp, q_ref, tf=tf)
    return G.simulation_guess(ocp, q_ref, tf=tf)


def solve_point(ocp: CollocationOCP, cbar: float, bound: str, n_starts: int, prev=None,
                trial=None) -> tuple[dict, object]:
    """Multistart solve of one point; keep the best converged start (defects re-checked)."""
    p = ocp.model.p
    row = dict(condition=ocp.cond.name, category=ocp.cond.category, cbar=cbar, bound=bound,
               l_B_m=p.bos_width_m, hof_boundary_m=float(hof_boundary(cbar, p.bos_width_m, bound)))
    t0 = time.perf_counter()
    try:
        q_ref = G.reference_configuration(ocp.model, cbar, ocp.cond.initial_contact)
    except RuntimeError as exc:
        row.update(status="failed: no reference configuration", success=False, note=str(exc),
                   wall_time_s=time.perf_counter() - t0, starts_tried=0, starts_converged=0)
        return row, None
    names = (["trial"] if trial is not None else []) + \
        [n for n in START_ORDER if n != "neighbour" or prev is not None]
    beta = 1.0 if bound == "upper" else -1.0
    sols = []
    for name in names[:n_starts]:
        w0 = _guess(ocp, name, q_ref, prev, trial)
        s = ocp.solve(w0, q_ref, beta, name)
        if s.success:
            s.defect = explicit_defects(ocp, s.w)
            s.success = s.defect < DEFECT_TOL
            if not s.success:
                s.status = "failed: explicit defects"
        sols.append(s)
    good = [s for s in sols if s.success]
    best = min(good, key=lambda s: s.objective) if good else \
        min(sols, key=lambda s: s.max_violation)
    rel = best.traj["rel_vel0_m_s"]
    row.update(status=best.status, success=best.success, iterations=best.iterations,
               objective=best.objective, max_violation=best.max_violation,
               defect_max=getattr(best, "defect", np.nan),
               rel_velocity_m_s=rel if best.success else np.nan,
               boundary_m=rel / p.omega0_per_s if best.success else np.nan,
               tf_s=best.traj["tf"], t_switch_s=best.traj["tds"] if ocp.has_ds else np.nan,
               winning_start=best.start if best.success else "",
               starts_tried=len(sols), starts_converged=len(good),
               converged_starts=";".join(s.start for s in good),
               wall_time_s=time.perf_counter() - t0)
    return row, (best.w if best.success else None)


def solve_condition(name: str, cfg: dict, cbars=None, bounds=None, n_starts=None) -> list[dict]:
    """Solve the points of one condition (one NLP build; warm starts along increasing cbar).

    ``cfg`` is the parsed YAML (``load_params().raw``); ``cbars``/``bounds`` select a batch.
    """
    model = Model(params_from_dict(cfg))
    cond = make_condition(name, cfg)
    ocp = CollocationOCP(model, cond, cfg["ocp"])
    n_starts = n_starts or cfg["fsr"]["starts_per_point"]
    tasks = [t for t in fsr_tasks(cfg, [name])
             if (cbars is None or any(abs(t[1] - c) < 1e-9 for c in cbars))
             and (bounds is None or t[2] in bounds)]
    rows = []
    for bound in ("upper", "lower"):
        prev = None
        for _, cb, b in sorted(t for t in tasks if t[2] == bound):  # neighbours: cbar order
            row, w = solve_point(ocp, cb, b, n_starts, prev)
            rows.append(row)
            prev = w if w is not None else prev
    if name in ("S",) and (bounds is None or "lower" in bounds):
        rows += [_defined_lower(model.p, cb, name) for cb in sorted({t[1] for t in tasks})]
    return rows


def _defined_lower(p, cbar, name):
    return dict(condition=name, category="S", cbar=cbar, bound="lower", l_B_m=p.bos_width_m,
                hof_boundary_m=0.0, boundary_m=0.0, rel_velocity_m_s=0.0, status="defined",
                success=True, starts_tried=0, starts_converged=0, wall_time_s=0.0)


def _worker(args):
    name, cfg, cbars, bounds, n_starts = args
    return solve_condition(name, cfg, cbars, bounds, n_starts)


def run_fsr(cfg: dict, conditions=CONDITIONS, workers: int | None = None, cbars=None,
            bounds=None, n_starts=None) -> list[dict]:
    """All conditions, one process per condition (``workers`` at a time)."""
    workers = workers or cfg["fsr"].get("workers", 1)
    order = sorted(conditions, key=lambda c: -len(fsr_tasks(cfg, [c])))
    jobs = [(c, cfg, cbars, bounds, n_starts) for c in order]
    if workers <= 1:
        out = [_worker(j) for j in jobs]
    else:
        with mp.get_context("fork").Pool(workers) as pool:
            out = pool.map(_worker, jobs, chunksize=1)
    return [r for rows in out for r in rows]


def continuous_fsr(rows: list[dict], l_b_m: float, step: float = 0.01,
                   conditions=("S", "Pmid", "Ppeak")) -> dict[str, np.ndarray]:
    """Cubic spline of each condition's upper boundary over cbar in [0, 1] (and Hof's).

    Failed points are left out with a warning; with fewer than 4 points the spline degrades to
    quadratic/linear interpolation (also warned), with fewer than 2 the column is NaN.
    """
    grid = np.round(np.arange(0.0, 1.0 + step / 2, step), 10)
    out = {"cbar": grid, "Hof": hof_boundary(grid, l_b_m)}
    for c in conditions:
        pts = [r for r in rows if r["condition"] == c and r["bound"] == "upper"
               and 0 <= r["cbar"] <= 1]
        bad = [r["cbar"] for r in pts if not r.get("success")]
        if bad:
            warnings.warn(f"continuous FSR {c}: failed points left out at cbar={bad}")
        ok = sorted((r["cbar"], r["boundary_m"]) for r in pts if r.get("success"))
        x = np.array([a for a, _ in ok])
        y = np.array([b for _, b in ok])
        if len(x) >= 4:
            out[c] = CubicSpline(x, y)(grid)
        elif len(x) >= 2:
            warnings.warn(f"continuous FSR {c}: only {len(x)} points, lower-order interpolation")
            out[c] = interp1d(x, y, kind="quadratic" if len(x) == 3 else "linear",
                              fill_value="extrapolate")(grid)
        else:
            warnings.warn(f"continuous FSR {c}: fewer than 2 converged points")
            out[c] = np.full_like(grid, np.nan)
        if len(x) and (x.min() > 0 or x.max() < 1):
            warnings.warn(f"continuous FSR {c}: extrapolated outside cbar [{x.min()}, {x.max()}]")
    return out
