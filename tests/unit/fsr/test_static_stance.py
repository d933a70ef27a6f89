"""A static right single stance exists within every range of motion and torque limit with the
thesis' 1.29 N·m/kg hip abduction (it cannot hold the pelvis level, but it need not)."""
import numpy as np

from stabmargin.fsr.guesses import static_stance
from stabmargin.fsr.model import Dynamics, Model
from stabmargin.fsr.parameters import load_params


def test_static_single_stance_inside_the_ranges_of_motion():
    p = load_params()
    assert p.raw["joints"]["hip"]["peak_torque_Nm_per_kg"]["positive"] == 1.29
    m = Model(p)
    margin_rad = 0.1
    qs, acts = static_stance(m, rom_margin_rad=margin_rad, com_margin_m=0.001)
    # independent check: the explicit forward dynamics of the held posture accelerate nothing
    ddq, _ = Dynamics(m).accelerations(qs, np.zeros(5), acts, "ss", 0.0)
    assert np.abs(ddq[1:]).max() < 1e-6
    th = np.asarray(m.joint_angles(qs)).ravel()
    assert np.all(th >= p.rom_lo + margin_rad - 1e-7) and np.all(th <= p.rom_hi - margin_rad + 1e-7)
    assert acts.min() >= -1e-7 and acts.max() <= 1 + 1e-7   # IPOPT: bounds to ~1e-8
    c = np.asarray(m.f_com(qs, np.zeros(5), np.zeros(5))[0]).ravel()
    assert abs(c[0] - qs[0]) <= 0.5 * p.foot_width_m
    pts = np.asarray(m.f_points(qs))
    assert pts[1, [m.point_names.index("edge_l_a"), m.point_names.index("edge_l_b")]].min() > 0


def test_the_guesses_target_is_a_held_stance():
    m = Model(load_params())
    from stabmargin.fsr.guesses import terminal_posture
    q, a = terminal_posture(m, with_activation=True)
    ddq, _ = Dynamics(m).accelerations(q, np.zeros(5), a, "ss", 0.0)
    assert np.abs(ddq[1:]).max() < 1e-6
