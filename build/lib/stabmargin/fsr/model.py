"""Six-body frontal-plane counterbalance model (Inkol 2018, ch. 6 / App. 9.3) in CasADi SX.

Frame: x lateral, positive = LEFTWARD; z up; platform surface at z = 0. Angles are absolute,
counter-clockwise from +x, ``q = (p_x, phi1, phi2, phi3, phi4)``. The chain starts at the stance
foot, which is fixed to the platform (body 2): stance ankle -> stance hip (phi1), stance hip ->
swing hip (phi2), swing hip -> swing ankle (phi3), swing ankle -> swing sole (phi4).

``stance="right"`` (the thesis' model; S, S'', Pmid, Ppeak): the right ankle sits at
(p_x, h_ankle); upright is (0, pi/2, 0, -pi/2, -pi/2). Relative joint angles (R ankle, R hip,
L hip, L ankle; sign + = ankle eversion / hip abduction on both sides, from the geometry: e.g. the
right leg leaning laterally over a flat foot is eversion):
``th1 = phi1 - pi/2, th2 = phi2 - phi1 + pi/2, th3 = phi3 - phi2 + pi/2, th4 = phi4 - phi3``.

``stance="left"`` (S': single support on the left foot): the left ankle sits at
(p_x + s, h_ankle), s the stance width, so the BoS frame (right boundary at p_x - w_foot/2) is the
same; upright is (0, pi/2, pi, 3pi/2, 3pi/2). Joints (L ankle, L hip, R hip, R ankle), same sign
convention, which here reads ``th1 = pi/2 - phi1, th2 = phi1 - phi2 + pi/2,
th3 = phi2 - phi3 + pi/2, th4 = phi3 - phi4``.

Joint torque tau_j acts on the distal body; the generalised forces are ``Q = (dth/dq)^T tau``,
i.e. ``(F_b, t1 - t2, t2 - t3, t3 - t4, t4)`` for the right stance (negated for the left).
"""
from __future__ import annotations

import casadi as ca
import numpy as np

from .parameters import Params

UPRIGHT = np.array([0.0, np.pi / 2, 0.0, -np.pi / 2, -np.pi / 2])
UPRIGHT_LEFT_STANCE = np.array([0.0, np.pi / 2, np.pi, 1.5 * np.pi, 1.5 * np.pi])
STANCES = ("right", "left")
N_Q, N_ACT = 5, 8
# actuator order: for joint j (R ankle, R hip, L hip, L ankle): (positive, negative) direction;
# in a left-stance model the joints are (L ankle, L hip, R hip, R ankle) in the same order
def _rot(phi):
    return ca.vertcat(ca.cos(phi), ca.sin(phi))


def _perp(phi):
    return ca.vertcat(-ca.sin(phi), ca.cos(phi))


def points(p: Params, q, stance: str = "right"):
    """Symbolic positions (2-vectors) of the CoMs of bodies 2..6 and of the landmarks.

    Landmarks by side (``ankle_r``, ``hip_r``, ``hip_l``, ``ankle_l``, the swing foot's ``sole_*``
    and sole edges ``edge_*_a/b``) and by role (``swing_sole``, ``swing_edge_a/b``).
    """
    px, f1, f2, f3, f4 = (q[i] for i in range(5))
    half = 0.5 * p.foot_width_m
    if stance == "right":
        ankle_st = ca.vertcat(px, p.ankle_height_m)
        up4 = _perp(f2)             # trunk "up" direction: perpendicular to the hip line
    else:
        ankle_st = ca.vertcat(px + p.stance_width_m, p.ankle_height_m)
        up4 = -_perp(f2)            # the hip line runs left -> right: up is the other normal
    hip_st = ankle_st + p.length[3] * _rot(f1)
    hip_sw = hip_st + p.length[4] * _rot(f2)
    ankle_sw = hip_sw + p.length[5] * _rot(f3)
    sole_sw = ankle_sw + p.length[6] * _rot(f4)
    # the swing foot's two sole edges: sole point -/+ half width across the foot axis
    edge_a, edge_b = sole_sw + half * _perp(f4), sole_sw - half * _perp(f4)
    st, sw = ("r", "l") if stance == "right" else ("l", "r")
    return {
        "com2": ca.vertcat(ankle_st[0], p.ankle_height_m - p.lc[2]),
        "com3": ankle_st + p.lc[3] * _rot(f1),
        "com4": hip_st + p.lc[4] * _rot(f2) + p.lc4_perp * up4,
        "com5": hip_sw + p.lc[5] * _rot(f3),
        "com6": ankle_sw + p.lc[6] * _rot(f4),
        f"ankle_{st}": ankle_st, f"hip_{st}": hip_st, f"hip_{sw}": hip_sw, f"ankle_{sw}": ankle_sw,
        f"sole_{sw}": sole_sw, f"edge_{sw}_a": edge_a, f"edge_{sw}_b": edge_b,
        "swing_sole": sole_sw, "swing_edge_a": edge_a, "swing_edge_b": edge_b}


def relative_angles(q, stance: str = "right"):
    """Joint angles (stance ankle, stance hip, swing hip, swing ankle), rad; zero at upright;
    + = ankle eversion / hip abduction."""
    th = ca.vertcat(q[1] - np.pi / 2, q[2] - q[1] + np.pi / 2, q[3] - q[2] + np.pi / 2,
                    q[4] - q[3])
    if stance == "right":
        return th
    return ca.vertcat(np.pi / 2 - q[1], q[1] - q[2] + np.pi / 2, q[2] - q[3] + np.pi / 2,
                      q[3] - q[4])


def relative_rates(dq, stance: str = "right"):
    """Joint angular velocities (4,), rad/s (same joints and signs as ``relative_angles``)."""
    rates = ca.vertcat(dq[1], dq[2] - dq[1], dq[3] - dq[2], dq[4] - dq[3])
    return rates if stance == "right" else -rates


def joint_coordinates(stance: str = "right"):
    """Affine map between the model's states (q, dq, a) and the stored decision variables
    (p_x, joint angles, pdot_x, joint angular velocities, a): ``x = T z + offset``.

    The joint angles and rates are those of ``model.relative_angles``/``relative_rates``, so
    the ranges of motion and the joint-velocity limit are simple variable bounds: no constraint
    rows (and no slacks) in the KKT system, 236 fewer rows at N = 29. An absolute angle is the
    upright one plus (right stance) or minus (left stance) the sum of the joint angles below it.
    """
    sign = 1.0 if stance == "right" else -1.0
    chain = sign * np.tril(np.ones((4, 4)))
    n_x = 2 * N_Q + N_ACT            # states (q, dq, a)
    T = np.eye(n_x)
    T[1:5, 1:5] = chain
    T[6:10, 6:10] = chain
    offset = np.zeros(n_x)
    offset[1:5] = (UPRIGHT if stance == "right" else UPRIGHT_LEFT_STANCE)[1:]
    return T, np.linalg.inv(T), offset


class Model:
    """Symbolic EOM ``M qdd + C qd + G = Q + J^T lam`` and derived functions (CasADi)."""

    def __init__(self, params: Params, stance: str = "right"):
        if stance not in STANCES:
            raise ValueError(f"unknown stance {stance!r}; expected one of {STANCES}")
        self.p = p = params
        self.stance = stance
        self.upright = (UPRIGHT if stance == "right" else UPRIGHT_LEFT_STANCE).copy()
        #: x of the stance ankle relative to p_x (the stance foot's centre), m
        self.stance_offset_m = 0.0 if stance == "right" else p.stance_width_m
        q, dq, ddq = (ca.SX.sym(n, N_Q) for n in ("q", "dq", "ddq"))
        self.q, self.dq, self.ddq = q, dq, ddq
        pts = points(p, q, stance)
        self.body_pos = [pts[f"com{i}"] for i in range(2, 7)]
        vel = [ca.jtimes(r, q, dq) for r in self.body_pos]
        phid = [0, dq[1], dq[2], dq[3], dq[4]]  # body 2 does not rotate
        T = 0.5 * p.m[1] * dq[0] ** 2
        V = 0
        for k, i in enumerate(range(2, 7)):
            T += 0.5 * p.m[i] * ca.dot(vel[k], vel[k]) + 0.5 * p.inertia[i] * phid[k] ** 2
            V += p.m[i] * p.g * self.body_pos[k][1]
        M = ca.hessian(T, dq)[0]
        G = ca.gradient(V, q)
        # C qd = dM/dt qd - dT/dq (identical to the Christoffel form, cheaper to build)
        cqd = ca.jtimes(M @ dq, q, dq) - ca.gradient(T, q)
        th = self.joint_angles(q)
        # Q = (dth/dq)^T tau (virtual work); dth/dq is constant
        self._joint_map = np.asarray(ca.DM(ca.jacobian(th, q)))
        V_spring = 0.5 * ca.sum1(p.stiffness * (th - p.rest_angle) ** 2)
        self.M, self.G, self.cqd, self.T, self.V = M, G, cqd, T, V
        f = ca.Function
        self.f_M = f("M", [q], [M])
        self.f_G = f("G", [q], [G])
        self.f_cqd = f("Cqd", [q, dq], [cqd])
        self.f_C = f("C", [q, dq], [self._christoffel(M, q, dq)])
        self.f_energy = f("E", [q, dq], [T, V, V_spring])
        # double support: the swing sole on the platform at stance width from the stance foot,
        # foot flat
        sole_x = q[0] + (p.stance_width_m if stance == "right" else 0.0)
        phi = ca.vertcat(pts["swing_sole"][0] - sole_x, pts["swing_sole"][1],
                         q[4] - self.upright[4])
        J = ca.jacobian(phi, q)
        self.f_phi = f("phi", [q], [phi])
        self.f_J = f("J", [q], [J])
        self.f_Jdot_dq = f("Jdqd", [q, dq], [ca.jtimes(J @ dq, q, dq)])
        self.f_points = f("points", [q], [ca.horzcat(*pts.values())], ["q"], ["P"])
        self.point_names = list(pts)
        self._build_com(dq, ddq)

    @staticmethod
    def _christoffel(M, q, dq):
        n = q.shape[0]
        dM = [ca.jacobian(M[:, j], q) for j in range(n)]  # dM[j][i, k] = dM_ij/dq_k
        C = ca.SX.zeros(n, n)
        for i in range(n):
            for j in range(n):
                C[i, j] = 0.5 * sum((dM[j][i, k] + dM[k][i, j] - dM[j][k, i]) * dq[k]
                                    for k in range(n))
        return C

    def _build_com(self, dq, ddq):
        p, q = self.p, self.q
        mh = p.m[2:7]
        c = sum(mh[k] * r for k, r in enumerate(self.body_pos)) / p.body_mass_kg
        cd = ca.jtimes(c, q, dq)
        cdd = ca.jtimes(cd, q, dq) + ca.jtimes(c, q, ddq)
        self.com_expr = c
        self.f_com = ca.Function("com", [q, dq, ddq], [c, cd, cdd])
        # ground reaction on bodies 2..6 and its moment about the origin (surface, x = 0)
        acc = [ca.jtimes(ca.jtimes(r, q, dq), q, dq) + ca.jtimes(r, q, ddq) for r in self.body_pos]
        phidd = [0, ddq[1], ddq[2], ddq[3], ddq[4]]
        F = sum(mh[k] * (acc[k] + ca.vertcat(0, p.g)) for k in range(5))
        Mo = sum(mh[k] * (r[0] * (acc[k][1] + p.g) - r[1] * acc[k][0])
                 + p.inertia[k + 2] * phidd[k] for k, r in enumerate(self.body_pos))
        self.f_ground = ca.Function("ground", [q, dq, ddq], [F, Mo])

    # --- joints and actuation -----------------------------------------------------------------
    def joint_angles(self, q):
        """Relative joint angles (stance ankle, stance hip, swing hip, swing ankle), rad."""
        return relative_angles(q, self.stance)

    def joint_rates(self, dq):
        """Relative joint angular velocities, rad/s."""
        return relative_rates(dq, self.stance)

    def joint_torques(self, q, dq, act):
        """Net joint torques (4,): active - damping - stiffness (symbolic or numeric)."""
        p = self.p
        th, thd = self.joint_angles(q), self.joint_rates(dq)
        gam = ca.vertcat(*[act[2 * j] * p.torque_max[2 * j] - act[2 * j + 1] * p.torque_max[2 * j + 1]
                           for j in range(4)])
        return gam - p.damping * thd - p.stiffness * (th - p.rest_angle)

    def generalised_forces(self, tau, f_b=0.0):
        """``Q = (F_b, 0, 0, 0, 0) + (dth/dq)^T tau``; for the right stance
        ``(F_b, t1 - t2, t2 - t3, t3 - t4, t4)``."""
        return ca.vertcat(f_b, ca.DM(self._joint_map[:, 1:].T) @ tau)

    def activation_rate(self, u, a):
        """De Groote et al. (2016) activation dynamics, 1/s."""
        p = self.p
        d = u - a
        s = ca.tanh(p.eta * d)
        return d * ((0.5 + 0.5 * s) / (p.t_act_s * (0.5 + 1.5 * a))
                    + (0.5 + 1.5 * a) / p.t_deact_s * (0.5 - 0.5 * s))




class Dynamics:
    """Numeric forward dynamics for simulation: state x = (q, dq, a) (18,), controls u (8,).

    ``mode`` "ss" (left foot free) or "ds" (left foot constrained, KKT system of the spec).
    ``platform_acc`` None leaves the platform free (F_b = 0); a callable t -> m/s^2 prescribes it.
    """

    def __init__(self, model: Model, damping=True, actuated=True, baumgarte_per_s=0.0):
        self.m, self.damping, self.actuated, self.alpha = model, damping, actuated, baumgarte_per_s
        q, dq, a = model.q, model.dq, ca.SX.sym("a", 8)
        tau = model.joint_torques(q, dq, a if actuated else ca.SX.zeros(8))
        if not damping:
            tau = tau + model.p.damping * model.joint_rates(dq)
        Q = model.generalised_forces(tau)
        self.f_rhs = ca.Function("rhs", [q, dq, a], [Q - model.cqd - model.G, model.M])

    def accelerations(self, q, dq, a, mode="ss", pacc=None):
        """Return (ddq (5,), lam (3,) or None)."""
        rhs, M = (np.asarray(v) for v in self.f_rhs(q, dq, a))
        rhs = rhs.ravel()
        if mode == "ss" and pacc is None:
            return np.linalg.solve(M, rhs), None
        if mode == "ss":
            ddq = np.empty(5)
            ddq[0] = pacc
            ddq[1:] = np.linalg.solve(M[1:, 1:], rhs[1:] - M[1:, 0] * pacc)
            return ddq, None
        J = np.asarray(self.m.f_J(q))
        gam = -np.asarray(self.m.f_Jdot_dq(q, dq)).ravel()
        if self.alpha:
            gam -= 2 * self.alpha * J @ dq + self.alpha ** 2 * np.asarray(self.m.f_phi(q)).ravel()
        if pacc is None:
            K = np.block([[M, -J.T], [J, np.zeros((3, 3))]])
            sol = np.linalg.solve(K, np.concatenate([rhs, gam]))
            return sol[:5], sol[5:]
        K = np.block([[M[1:, 1:], -J[:, 1:].T], [J[:, 1:], np.zeros((3, 3))]])
        b = np.concatenate([rhs[1:] - M[1:, 0] * pacc, gam - J[:, 0] * pacc])
        sol = np.linalg.solve(K, b)
        return np.concatenate([[pacc], sol[:4]]), sol[4:]

    def xdot(self, t, x, u, mode="ss", platform_acc=None):
        q, dq, a = x[:5], x[5:10], x[10:18]
        pacc = None if platform_acc is None else platform_acc(t)
        ddq, _ = self.accelerations(q, dq, a, mode, pacc)
        adot = np.asarray(self.m.activation_rate(ca.DM(u), ca.DM(a))).ravel()
        return np.concatenate([dq, ddq, adot])
