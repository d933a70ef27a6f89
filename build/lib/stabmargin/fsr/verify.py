"""Independent checks of a collocation solution: defects with the explicit ODE, re-simulation."""
from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp

from .collocation import CollocationOCP
from .model import Dynamics

# Explicit 8th order: the activation time constants (15 ms) make the ODE only mildly stiff, and
# an implicit method's finite-difference Jacobians cost far more at these tolerances.
IVP_METHOD = "DOP853"


def explicit_defects(ocp: CollocationOCP, w: np.ndarray) -> float:
    """Max |trapezoidal defect| recomputed with the explicit forward dynamics (numpy solve).

    This does not reuse the NLP's implicit residuals, so it also checks that the implicit
    formulation is the spec's ODE (``[[M, -J^T], [J, 0]]`` system in double support).
    """
    dyn = Dynamics(ocp.model, baumgarte_per_s=ocp.cfg.get("baumgarte_per_s", 0.0))
    V = ocp.unpack(np.asarray(w))
    X, U = V["X"], V["U"]
    t = ocp.node_times(float(V["tds"][0, 0]), float(V["tf"][0, 0]))
    worst, k0 = 0.0, 0
    for s in ocp.mesh:
        f = [dyn.xdot(0.0, X[:, k], U[:, k], s.mode, lambda _t, a=s.acc: a)
             for k in range(k0, k0 + s.n + 1)]
        for j in range(s.n):
            k = k0 + j
            h = t[k + 1] - t[k]
            d = X[:, k + 1] - X[:, k] - h / 2 * (f[j] + f[j + 1])
            worst = max(worst, float(np.abs(d).max()))
        k0 += s.n
    return worst


def resimulate(ocp: CollocationOCP, w: np.ndarray, rtol: float = 1e-9) -> dict:
    """Forward-simulate with the solution's controls (linear between nodes, as trapezoidal
    collocation assumes) from its initial state; double support until the switch time.

    Returns
    -------
    dict with ``t`` (N,), ``com_nlp`` and ``com_sim`` (N, 2) CoM positions (m),
    ``max_error_m`` (largest Euclidean CoM distance) and ``success``.
    """
    m = ocp.model
    dyn = Dynamics(m, baumgarte_per_s=ocp.cfg.get("baumgarte_per_s", 0.0))
    V = ocp.unpack(np.asarray(w))
    X, U = V["X"], V["U"]
    tds, tf = float(V["tds"][0, 0]), float(V["tf"][0, 0])
    t = ocp.node_times(tds, tf)
    tu, iu = np.unique(t, return_index=True)

    def u_of(tt):
        return np.array([np.interp(tt, tu, U[r, iu]) for r in range(8)])

    phases = [("ds", 0.0, tds)] if ocp.has_ds and tds > 0 else []
    phases.append(("ss", tds if ocp.has_ds else 0.0, tf))
    x, sim, ok = X[:, 0].copy(), {}, True
    for mode, a, b in phases:
        te = np.unique(t[(t >= a) & (t <= b)])
        r = solve_ivp(lambda tt, xx: dyn.xdot(tt, xx, u_of(tt), mode, ocp.cond.acceleration),
                      (a, b), x, method=IVP_METHOD, t_eval=te, rtol=rtol, atol=rtol)
        ok &= r.success and r.y.shape[1] == len(te)
        for tt, xx in zip(r.t, r.y.T):
            sim[round(tt, 12)] = xx
        x = r.y[:, -1] if r.y.shape[1] else x
    com = lambda xx: np.asarray(m.f_com(xx[:5], xx[5:10], np.zeros(5))[0]).ravel()
    com_nlp = np.array([com(X[:, k]) for k in range(len(t))])
    com_sim = np.array([com(sim.get(round(tt, 12), np.full(18, np.nan))) for tt in t])
    err = np.linalg.norm(com_nlp - com_sim, axis=1)
    return dict(t=t, com_nlp=com_nlp, com_sim=com_sim, max_error_m=float(np.nanmax(err)),
                success=bool(ok and np.all(np.isfinite(err))))


def local_resimulation_error(ocp: CollocationOCP, w: np.ndarray, rtol: float = 1e-9) -> float:
    """Largest CoM error (m) after simulating each mesh interval from its start node.

    Separates the discretisation error from the open-loop divergence of the unstable body that
    dominates :func:`resimulate` over a whole horizon.
    """
    m = ocp.model
    dyn = Dynamics(m, baumgarte_per_s=ocp.cfg.get("baumgarte_per_s", 0.0))
    V = ocp.unpack(np.asarray(w))
    X, U = V["X"], V["U"]
    t = ocp.node_times(float(V["tds"][0, 0]), float(V["tf"][0, 0]))
    com = lambda xx: np.asarray(m.f_com(xx[:5], xx[5:10], np.zeros(5))[0]).ravel()
    worst, k0 = 0.0, 0
    for s in ocp.mesh:
        for k in range(k0, k0 + s.n):
            if t[k + 1] - t[k] <= 1e-12:
                continue
            uk, uk1, tk, h = U[:, k], U[:, k + 1], t[k], t[k + 1] - t[k]
            r = solve_ivp(lambda tt, xx: dyn.xdot(tt, xx, uk + (uk1 - uk) * (tt - tk) / h,
                                                  s.mode, lambda _t, a=s.acc: a),
                          (t[k], t[k + 1]), X[:, k], method=IVP_METHOD, rtol=rtol, atol=rtol)
            worst = max(worst, float(np.linalg.norm(com(r.y[:, -1]) - com(X[:, k + 1]))))
        k0 += s.n
    return worst
