"""A static right single stance exists within every range of motion and torque limit with the
thesis' 1.29 N·m/kg hip abduction (it cannot hold the pelvis level, but it need not)."""
import casadi as ca
import numpy as np

from stabmargin.fsr.model import Dynamics, Model, load_params


def test_static_single_stance_inside_the_ranges_of_motion():
    p = load_params()
    assert p.raw["joints"]["hip"]["peak_torque_Nm_per_kg"]["positive"] == 1.29
    m = Model(p)
    q, a = ca.SX.sym("q", 5), ca.SX.sym("a", 8)
    tau = m.joint_torques(q, ca.SX.zeros(5), a)
    residual = (m.f_G(q) - m.generalised_forces(tau))[1:]
    P = m.f_points(q)
    col = {n: P[:, i] for i, n in enumerate(m.point_names)}
    com = m.f_com(q, ca.SX.zeros(5), ca.SX.zeros(5))[0]
    margin_rad, half = 0.1, 0.5 * p.foot_width_m - 0.001
    g = ca.vertcat(q[0], residual, com[0], m.joint_angles(q), col["swing_edge_a"][1],
                   col["swing_edge_b"][1])
    lbg = np.r_[0, [0] * 4, -half, p.rom_lo + margin_rad, 0.003, 0.003]
    ubg = np.r_[0, [0] * 4, half, p.rom_hi - margin_rad, np.inf, np.inf]
    solver = ca.nlpsol("stance", "ipopt", {"x": ca.vertcat(q, a), "f": ca.sumsqr(a), "g": g},
                       {"ipopt": {"print_level": 0}, "print_time": False})
    r = solver(x0=np.r_[m.upright, [0.3] * 8], lbx=np.r_[[-10] * 5, [0] * 8],
               ubx=np.r_[[10] * 5, [1] * 8], lbg=lbg, ubg=ubg)
    assert solver.stats()["return_status"] == "Solve_Succeeded"
    x = np.asarray(r["x"]).ravel()
    qs, acts = x[:5], x[5:]
    # independent check: the explicit forward dynamics of the held posture accelerate nothing
    ddq, _ = Dynamics(m).accelerations(qs, np.zeros(5), acts, "ss", 0.0)
    assert np.abs(ddq[1:]).max() < 1e-6
    th = np.asarray(m.joint_angles(qs)).ravel()
    assert np.all(th >= p.rom_lo + margin_rad - 1e-7) and np.all(th <= p.rom_hi - margin_rad + 1e-7)
    assert acts.min() >= -1e-7 and acts.max() <= 1 + 1e-7   # IPOPT: bounds to ~1e-8
    c = np.asarray(m.f_com(qs, np.zeros(5), np.zeros(5))[0]).ravel()
    assert abs(c[0] - qs[0]) <= 0.5 * p.foot_width_m
