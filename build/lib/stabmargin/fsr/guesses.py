"""Reference configurations (small NLP) and initial guesses for the collocation NLP."""
from __future__ import annotations

import casadi as ca
import numpy as np
from scipy.integrate import solve_ivp

from .collocation import CollocationOCP
from .model import UPRIGHT, Dynamics, Model

_REF_CACHE: dict = {}


def reference_configuration(model: Model, cbar: float, contact: str, clearance_m: float = 0.002,
                            ankle_distance_m: float = 0.201, rom_margin_rad: float = 1e-3
                            ) -> np.ndarray:
    """Posture ``q_ref`` (5,) whose CoM is at ``cbar``, closest to upright.

    Regulariser: sum of squared relative joint angles (all zero when upright), subject to the CoM
    position, the ranges of motion, no leg collision and either the double-support constraint
    (``contact="ds"``: S, S') or the left foot >= ``clearance_m`` above the platform
    (``contact="ss"``: S''). The platform coordinate is 0. The posture meets the ranges of motion,
    clearance and ankle distance strictly (defaults: 1 mrad, 1 mm above the OCP's limits) so that
    the OCP's path constraints are inactive at the fixed initial node.

    Raises
    ------
    RuntimeError
        If IPOPT does not converge (the category has no such posture).
    """
    key = (id(model), round(cbar, 9), contact)
    if key in _REF_CACHE:
        return _REF_CACHE[key].copy()
    p = model.p
    q = ca.SX.sym("q", 5)
    com = model.f_com(q, ca.SX.zeros(5), ca.SX.zeros(5))[0]
    P = model.f_points(q)
    names = model.point_names
    col = {n: P[:, i] for i, n in enumerate(names)}
    target = -0.5 * p.foot_width_m + cbar * p.bos_width_m
    g = [q[0], com[0] - target]
    lbg, ubg = [0, 0], [0, 0]
    th = model.joint_angles(q)
    g.append(th)
    lbg += list(p.rom_lo + rom_margin_rad)
    ubg += list(p.rom_hi - rom_margin_rad)
    d = col["ankle_l"] - col["ankle_r"]
    g.append(ca.dot(d, d))
    lbg.append(ankle_distance_m ** 2)
    ubg.append(np.inf)
    if contact == "ds":
        g.append(model.f_phi(q))
        lbg += [0, 0, 0]
        ubg += [0, 0, 0]
    else:
        g.append(ca.vertcat(col["swing_edge_a"][1], col["swing_edge_b"][1]))
        lbg += [clearance_m] * 2
        ubg += [np.inf] * 2
    solver = ca.nlpsol("qref", "ipopt", {"x": q, "f": ca.sumsqr(th), "g": ca.vertcat(*g)},
                       {"ipopt": {"print_level": 0, "tol": 1e-12}, "print_time": False})
    best = None
    starts = _posture_starts(model, cbar)
    for x0 in starts:  # small multistart: the NLP is non-convex for cbar > 1
        r = solver(x0=x0, lbg=np.array(lbg, float), ubg=np.array(ubg, float))
        if solver.stats()["return_status"] == "Solve_Succeeded" and \
                (best is None or float(r["f"]) < float(best["f"])):
            best = r
    if best is None:
        raise RuntimeError(f"no reference configuration for cbar={cbar}, contact={contact} "
                           f"within the ranges of motion (IPOPT, {len(starts)} starts)")
    qr = np.asarray(best["x"]).ravel()
    _REF_CACHE[key] = qr
    return qr.copy()


def _posture_starts(model: Model, cbar):
    """Upright plus leaning postures (legs tilted towards the CoM target, swing leg abducted).

    A left-stance model gets the mirror images of the right stance's starts for 1 - cbar
    (absolute angles phi -> pi - phi).
    """
    if model.stance == "left":
        return [np.r_[0.0, np.pi - q[1:]] for q in _right_stance_starts(1.0 - cbar)]
    return _right_stance_starts(cbar)


def _right_stance_starts(cbar):
    lean = np.clip(cbar - 0.5, -0.6, 1.2) * 0.5
    out = [UPRIGHT.copy()]
    for k, abd in ((1.0, 0.0), (1.0, 0.4), (0.5, 0.6)):
        q = UPRIGHT.copy()
        q[1] -= k * lean
        q[2] += 0.2 * lean
        q[3] = q[2] - np.pi / 2 + abd * np.sign(lean or 1.0)
        q[4] = q[3]
        out.append(q)
    return out


def static_stance(model: Model, rom_margin_rad: float = 1e-3, com_margin_m: float = 0.005,
                  clearance_m: float = 3e-3, ankle_distance_m: float = 0.21):
    """A static single stance on the model's stance foot with the least squared activation:
    gravity balanced by the springs and activations in [0, 1] (torque limits), every joint at
    least ``rom_margin_rad`` inside its range, the CoM ``com_margin_m`` inside the stance foot,
    the swing foot ``clearance_m`` up and the ankles ``ankle_distance_m`` apart.

    Returns ``(q (5,), a (8,))``. Raises RuntimeError if IPOPT finds no such posture.
    """
    p = model.p
    q, a = ca.SX.sym("q", 5), ca.SX.sym("a", 8)
    tau = model.joint_torques(q, ca.SX.zeros(5), a)
    res = (model.f_G(q) - model.generalised_forces(tau))[1:]
    P = model.f_points(q)
    col = {n: P[:, i] for i, n in enumerate(model.point_names)}
    c = model.f_com(q, ca.SX.zeros(5), ca.SX.zeros(5))[0]
    d = col["ankle_l"] - col["ankle_r"]
    g = ca.vertcat(q[0], res, c[0] - model.stance_offset_m, model.joint_angles(q),
                   col["swing_edge_a"][1], col["swing_edge_b"][1], ca.dot(d, d))
    half = 0.5 * p.foot_width_m - com_margin_m
    lbg = np.r_[0, [0] * 4, -half, p.rom_lo + rom_margin_rad, clearance_m, clearance_m,
                ankle_distance_m ** 2]
    ubg = np.r_[0, [0] * 4, half, p.rom_hi - rom_margin_rad, np.inf, np.inf, np.inf]
    solver = ca.nlpsol("stance", "ipopt", {"x": ca.vertcat(q, a), "f": ca.sumsqr(a), "g": g},
                       {"ipopt": {"print_level": 0}, "print_time": False})
    r = solver(x0=np.r_[model.upright, [0.3] * 8], lbx=np.r_[[-10] * 5, [0] * 8],
               ubx=np.r_[[10] * 5, [1] * 8], lbg=lbg, ubg=ubg)
    if solver.stats()["return_status"] != "Solve_Succeeded":
        raise RuntimeError(f"no static single stance on the {model.stance} foot")
    x = np.asarray(r["x"]).ravel()
    return x[:5], x[5:]


def terminal_posture(model: Model, with_activation: bool = False):
    """The guesses' target: ``static_stance`` with its default margins (cached per model). The
    least-activation stance leans to the hip limits; postures well inside every range exist too
    (tests/unit/fsr/test_static_stance.py).

    Returns ``q`` (5,), or ``(q, a)`` with the static activations (8,) if ``with_activation``.
    """
    key = (id(model), "terminal")
    if key not in _REF_CACHE:
        _REF_CACHE[key] = np.concatenate(static_stance(model))
    x = _REF_CACHE[key]
    return (x[:5].copy(), x[5:].copy()) if with_activation else x[:5].copy()


def resample_to_mesh(t_s: np.ndarray, values: np.ndarray, t_mesh: np.ndarray) -> np.ndarray:
    """Resample a trajectory (rows = samples) to mesh times by cubic interpolation.

    Parameters
    ----------
    t_s : (n,) sample times, s (increasing). values : (n, k) array. t_mesh : (N,) times, s;
    the trajectory's time axis is scaled to span the mesh (as the thesis mapped a trial onto it).

    Returns
    -------
    (N, k) array.
    """
    from scipy.interpolate import CubicSpline
    t_s = np.asarray(t_s, float)
    tau = (t_s - t_s[0]) / (t_s[-1] - t_s[0]) * (t_mesh[-1] - t_mesh[0]) + t_mesh[0]
    return CubicSpline(tau, np.asarray(values, float), axis=0)(t_mesh)


def guess_from_states(ocp: CollocationOCP, t, X, U, tds, tf) -> np.ndarray:
    """Decision vector from node states/controls; accelerations by differentiation."""
    X = np.asarray(X, float)
    parts = {"X": X, "U": np.clip(U, 0, 1), "tds": tds, "tf": tf}
    dd = np.gradient(X[5:10], t, axis=1, edge_order=1) if len(set(np.round(t, 12))) == len(t) \
        else np.zeros((5, len(t)))
    k0 = 0
    for i, s in enumerate(ocp.mesh):
        parts[f"A{i}"] = dd[1:, k0: k0 + s.n + 1]
        if s.mode == "ds":  # static share of the body weight on the left foot
            parts[f"L{i}"] = np.array([[0.0], [0.5 * ocp.model.p.body_mass_kg * ocp.model.p.g],
                                       [0.0]])
        k0 += s.n
    return ocp.pack(parts)


def posture_path_guess(ocp: CollocationOCP, t, Q, A, tds, tf) -> np.ndarray:
    """Decision vector from a posture path ``Q`` (5 x N) and activations ``A`` (8 x N) at the
    mesh times ``t``: the platform row follows the condition, velocities by differentiation."""
    Q = np.array(Q, float)
    Q[0] = [ocp.cond.platform_state(ti)[0] for ti in t]
    dQ = np.gradient(Q, t, axis=1)
    dQ[0] = [ocp.cond.platform_state(ti)[1] for ti in t]
    return guess_from_states(ocp, t, np.vstack([Q, dQ, A]), A, tds, tf)


def interpolation_guess(ocp: CollocationOCP, q_ref, tf=1.0, tds=0.02, act=0.1) -> np.ndarray:
    """Linear path in joint space from ``q_ref`` to the single-stance terminal posture."""
    tds = tds if ocp.has_ds else 0.0
    t = ocp.node_times(tds, tf)
    s = 0.5 - 0.5 * np.cos(np.pi * t / tf)        # smooth start and stop
    qT, aT = terminal_posture(ocp.model, with_activation=True)
    Q = q_ref[:, None] + (qT - q_ref)[:, None] * s[None]
    A = act + (aT - act)[:, None] * s[None]
    return posture_path_guess(ocp, t, Q, A, tds, tf)


def simulation_guess(ocp: CollocationOCP, q_ref, tf=1.0, tds=0.02, kp=300.0, kd=40.0,
                     dq0=None) -> np.ndarray:
    """Forward simulation of the model under a joint PD law towards the terminal posture.

    The PD torque is mapped onto the excitation pairs (agonist/antagonist), so the guess is
    dynamically consistent with the activation dynamics; double support for ``tds`` then single.
    """
    m, cond = ocp.model, ocp.cond
    dyn = Dynamics(m)
    th_T = np.asarray(m.joint_angles(terminal_posture(m))).ravel()
    p = m.p

    def control(x):
        th = np.asarray(m.joint_angles(x[:5])).ravel()
        thd = np.asarray(m.joint_rates(x[5:10])).ravel()
        gam = kp * (th_T - th) - kd * thd
        u = np.zeros(8)
        u[0::2] = np.clip(gam / p.torque_max[0::2], 0, 1)
        u[1::2] = np.clip(-gam / p.torque_max[1::2], 0, 1)
        return u

    x0 = np.concatenate([q_ref, np.zeros(5) if dq0 is None else dq0, np.zeros(8)])
    x0[5] = cond.v0_m_s
    t_nodes = ocp.node_times(tds if ocp.has_ds else 0.0, tf)
    X = np.empty((18, len(t_nodes)))
    X[:, 0] = x0
    mode = "ds" if ocp.has_ds else "ss"
    for k in range(1, len(t_nodes)):
        t0, t1 = t_nodes[k - 1], t_nodes[k]
        if mode == "ds" and t0 >= tds - 1e-12:
            mode = "ss"
        if t1 > t0:
            r = solve_ivp(lambda t, x: dyn.xdot(t, x, control(x), mode, cond.acceleration),
                          (t0, t1), X[:, k - 1], rtol=1e-5, atol=1e-7)
            X[:, k] = r.y[:, -1] if r.success and np.all(np.isfinite(r.y[:, -1])) else X[:, k - 1]
        else:
            X[:, k] = X[:, k - 1]
        X[10:, k] = np.clip(X[10:, k], 0, 1)
    U = np.stack([control(x) for x in X.T], axis=1)
    return guess_from_states(ocp, t_nodes, X, U, tds, tf)


def neighbour_guess(ocp: CollocationOCP, w_prev: np.ndarray, q_ref) -> np.ndarray:
    """Warm start from a neighbouring point's solution, shifted onto the new ``q_ref``."""
    V = ocp.unpack(np.asarray(w_prev, float))
    dq = (np.asarray(q_ref) - V["X"][:5, 0])
    V["X"] = V["X"].copy()
    V["X"][:5] += dq[:, None] * np.linspace(1, 0, V["X"].shape[1])[None]
    return ocp.pack(V)


def transfer_guess(ocp_from: CollocationOCP, w: np.ndarray, ocp_to: CollocationOCP) -> np.ndarray:
    """Map a solution of one NLP structure onto another's mesh (linear in time)."""
    V = ocp_from.unpack(np.asarray(w, float))
    tds, tf = float(V["tds"][0, 0]), float(V["tf"][0, 0])
    t_from = ocp_from.node_times(tds, tf)
    lo, hi = ocp_to.lbw[ocp_to.blocks["tds"][0]], ocp_to.ubw[ocp_to.blocks["tds"][0]]
    tds_to = float(np.clip(tds, lo, hi))
    t_to = ocp_to.node_times(tds_to, tf)
    tu, iu = np.unique(t_from, return_index=True)
    X = np.array([np.interp(t_to, tu, row[iu]) for row in V["X"]])
    U = np.array([np.interp(t_to, tu, row[iu]) for row in V["U"]])
    return guess_from_states(ocp_to, t_to, X, U, tds_to, tf)
