"""S′: single support on the left foot, built from its own (left-rooted) kinematic chain, checked
against the thesis' right-stance model through the mirror about the midline between the ankles.

Mirror map (x → s − x, s = stance width; the platform is at rest in S-type conditions):
absolute angles φ → π − φ, angular rates → −rates, activations and excitations unchanged
(the joints are listed stance ankle, stance hip, swing hip, swing ankle in both models),
c̄ → 1 − c̄, lateral velocities → −velocities, so the upper boundary of one is the negated
β = −1 boundary of the other.
"""
import numpy as np
import pytest

from stabmargin.fsr import guesses as G
from stabmargin.fsr.collocation import CollocationOCP
from stabmargin.fsr.conditions import make_condition
from stabmargin.fsr.sweep import _run_start
from stabmargin.fsr.model import Model
from stabmargin.fsr.parameters import load_params


def mirror_q(q):
    q = np.asarray(q, float)
    return np.r_[-q[0], np.pi - q[1:]]


@pytest.fixture(scope="module")
def models():
    p = load_params()
    return p, Model(p, stance="right"), Model(p, stance="left")


def test_mirrored_state_has_the_same_energy_and_mirrored_com(models):
    p, right, left = models
    rng = np.random.default_rng(3)
    s = p.stance_width_m
    for _ in range(20):
        q = right.upright + np.r_[0.0, rng.normal(0, 0.3, 4)]
        dq = np.r_[0.0, rng.normal(0, 2.0, 4)]
        ddq = np.r_[0.0, rng.normal(0, 5.0, 4)]
        e_r = [float(v) for v in right.f_energy(q, dq)]
        e_l = [float(v) for v in left.f_energy(mirror_q(q), -dq)]
        assert np.allclose(e_r, e_l, rtol=1e-12, atol=1e-9)
        c_r, cd_r, cdd_r = (np.asarray(v).ravel() for v in right.f_com(q, dq, ddq))
        c_l, cd_l, cdd_l = (np.asarray(v).ravel() for v in left.f_com(mirror_q(q), -dq, -ddq))
        assert c_l == pytest.approx([s - c_r[0], c_r[1]], abs=1e-12)
        assert cd_l == pytest.approx([-cd_r[0], cd_r[1]], abs=1e-10)
        assert cdd_l == pytest.approx([-cdd_r[0], cdd_r[1]], abs=1e-9)
        # same joint angles, so the same springs, ranges of motion and actuators apply
        assert np.allclose(np.asarray(right.joint_angles(q)).ravel(),
                           np.asarray(left.joint_angles(mirror_q(q))).ravel(), atol=1e-12)


def test_left_stance_keeps_the_left_foot_on_the_platform(models):
    p, _, left = models
    pts = np.asarray(left.f_points(left.upright))
    ankle_l = pts[:, left.point_names.index("ankle_l")]
    assert ankle_l == pytest.approx([p.stance_width_m, p.ankle_height_m], abs=1e-12)
    c = np.asarray(left.f_com(left.upright, np.zeros(5), np.zeros(5))[0]).ravel()
    # upright: CoM midway between the ankles at the thesis' height
    assert c == pytest.approx([p.stance_width_m / 2, p.com_height_m], abs=1e-9)


@pytest.mark.parametrize("cbar", [1.0, 1.25, 1.5])
def test_reference_configuration_is_the_mirror_of_s_double_prime(models, cbar):
    """S′ postures exist over the whole grid (single support on the left foot) and are the
    mirror images of S″'s at 1 − c̄ (same small NLP, same regulariser)."""
    p, right, left = models
    q_left = G.reference_configuration(left, cbar, "ss")
    q_right = G.reference_configuration(right, 1.0 - cbar, "ss")
    c = np.asarray(left.f_com(q_left, np.zeros(5), np.zeros(5))[0]).ravel()
    assert (c[0] + 0.5 * p.foot_width_m) / p.bos_width_m == pytest.approx(cbar, abs=1e-9)
    pts = np.asarray(left.f_points(q_left))
    edges = [left.point_names.index(n) for n in ("edge_r_a", "edge_r_b")]
    assert pts[1, edges].min() >= 0.002 - 1e-9                  # the right foot is off the floor
    assert np.allclose(q_left, mirror_q(q_right), atol=1e-6)


def test_s_prime_solution_mirrors_s_double_prime(models):
    """S′ at c̄ = 1 (upper) and S″ at c̄ = 0 with β = −1, each solved from its own guess:
    the same boundary (negated) and mirrored trajectories within solver tolerance."""
    p, right, left = models
    ocp_l = CollocationOCP(left, make_condition("S_left", p.raw), p.raw["ocp"])
    ocp_r = CollocationOCP(right, make_condition("S_right", p.raw), p.raw["ocp"])
    q_l = G.reference_configuration(left, 1.0, "ss")
    q_r = G.reference_configuration(right, 0.0, "ss")
    sl = _run_start(ocp_l, "interp", q_l, 1.0, G.interpolation_guess(ocp_l, q_l))
    sr = _run_start(ocp_r, "interp", q_r, -1.0, G.interpolation_guess(ocp_r, q_r))
    assert sl.success and sr.success, (sl.status, sr.status)
    assert sl.defect < 1e-6 and sr.defect < 1e-6
    assert sl.traj["rel_vel0_m_s"] == pytest.approx(-sr.traj["rel_vel0_m_s"], abs=1e-7)
    assert sl.traj["tf"] == pytest.approx(sr.traj["tf"], abs=1e-5)
    Xl, Xr = sl.traj["X"], sr.traj["X"]
    assert np.abs(Xl[1:5] - (np.pi - Xr[1:5])).max() < 1e-6
    assert np.abs(Xl[6:10] + Xr[6:10]).max() < 1e-5
    assert np.abs(Xl[10:] - Xr[10:]).max() < 1e-6
    # the left-stance solution ends at rest over the left foot
    c = np.asarray(left.f_com(Xl[:5, -1], Xl[5:10, -1], np.zeros(5))[0]).ravel()
    assert abs(c[0] - p.stance_width_m) <= 0.5 * p.foot_width_m
