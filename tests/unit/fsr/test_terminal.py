"""Terminal conditions of the FSR NLP: the thesis' (CoM velocity and acceleration equal to the
platform's at tf) and static_hold (a posture the activations can hold)."""
import numpy as np
import pytest

from stabmargin.fsr import guesses as G
from stabmargin.fsr.collocation import TERMINALS, CollocationOCP
from stabmargin.fsr.conditions import make_condition
from stabmargin.fsr.sweep import _run_start
from stabmargin.fsr.model import Dynamics, Model
from stabmargin.fsr.parameters import load_params


@pytest.fixture(scope="module")
def solutions():
    p = load_params()
    m = Model(p)
    cond = make_condition("S", p.raw)
    q_ref = G.reference_configuration(m, 0.75, "ds")
    out = {}
    for terminal in TERMINALS:
        ocp = CollocationOCP(m, cond, p.raw["ocp"], start_state="lift_only", terminal=terminal)
        out[terminal] = (ocp, _run_start(ocp, "interp", q_ref, 1.0,
                                         G.interpolation_guess(ocp, q_ref)))
    return m, out


@pytest.mark.parametrize("terminal", TERMINALS)
def test_terminal_state_meets_its_condition(solutions, terminal):
    """Checked with the explicit forward dynamics, not the NLP's rows."""
    m, out = solutions
    ocp, sol = out[terminal]
    assert sol.success, sol.status
    assert sol.defect < 1e-6
    X, U = sol.traj["X"], sol.traj["U"]
    q, dq, a = X[:5, -1], X[5:10, -1], X[10:, -1]
    ddq, _ = Dynamics(m).accelerations(q, dq, a, "ss", 0.0)
    c, cd, cdd = (np.asarray(v).ravel() for v in m.f_com(q, dq, ddq))
    half = 0.5 * m.p.foot_width_m
    assert abs(c[0] - q[0]) <= half - ocp.cfg["com_margin_m"] + 1e-7   # CoM inside the right foot
    assert np.abs(cd - [dq[0], 0.0]).max() < 1e-6                        # CoM at rest on the platform
    assert np.abs(cdd).max() < 1e-5
    if terminal == "static_hold":
        # every joint at rest and not accelerating, activations steady: a held posture
        assert np.abs(dq[1:]).max() < 1e-8
        assert np.abs(ddq[1:]).max() < 1e-5
        adot = np.asarray(m.activation_rate(U[:, -1], a)).ravel()
        assert np.abs(adot).max() < 1e-6
        assert a.min() >= -1e-7 and a.max() <= 1 + 1e-7


def test_static_hold_is_no_larger_than_the_thesis_condition(solutions):
    """static_hold adds conditions at tf, so it cannot give a farther boundary (same start; the
    thesis' one may stop at a CoM momentarily at rest with the joints still moving)."""
    _, out = solutions
    thesis, hold = out["thesis"][1].traj, out["static_hold"][1].traj
    assert hold["rel_vel0_m_s"] >= thesis["rel_vel0_m_s"] - 1e-4


def test_static_hold_rows_replace_the_com_rows(solutions):
    _, out = solutions
    labels = {t: set(ocp.labels) for t, (ocp, _) in out.items()}
    assert {"T_vel", "T_acc"} <= labels["thesis"] and not {"T_vel", "T_acc"} & labels["static_hold"]
    assert {"T_joints_at_rest", "T_joints_not_accelerating", "T_activation_steady"} <= \
        labels["static_hold"]
