"""Start-state rules of the FSR (free, lift_only, foot_at_rest): what each NLP constrains at t0 and
what the solutions do there."""
import numpy as np
import pytest

from stabmargin.fsr import guesses as G
from stabmargin.fsr.collocation import START_STATES, CollocationOCP
from stabmargin.fsr.conditions import make_condition
from stabmargin.fsr.sweep import _run_start
from stabmargin.fsr.model import Model
from stabmargin.fsr.parameters import load_params

INITIAL_VELOCITY_ROWS = {"free": {}, "lift_only": {"v0_no_slide": 1, "v0_edges_up": 2},
                         "foot_at_rest": {"v0_foot_at_rest": 3}}


@pytest.fixture(scope="module")
def built():
    p = load_params()
    m = Model(p)
    cond = make_condition("S", p.raw)
    ocps = {rule: CollocationOCP(m, cond, p.raw["ocp"], start_state=rule) for rule in START_STATES}
    return m, ocps


def _rows_without(ocp, labels):
    keep = np.array([lab not in labels for lab in ocp.labels])
    return keep


def test_rules_differ_only_in_initial_velocity_rows(built):
    """Same variables, bounds and constraint rows, except the rule's own rows at t0."""
    m, ocps = built
    rng = np.random.default_rng(1)
    ref = ocps["free"]
    w = rng.uniform(-0.3, 0.3, ref.nw) + np.clip(ref.pack({}), -1, 1)
    par = np.r_[G.reference_configuration(m, 0.25, "ds"), 1.0]
    g_ref = np.asarray(ref.f_g(w, par)).ravel()
    for rule, ocp in ocps.items():
        extra = INITIAL_VELOCITY_ROWS[rule]
        counts = {lab: ocp.labels.count(lab) for lab in extra}
        assert counts == extra, rule
        assert not any(lab.startswith("v0_") for lab in ref.labels)
        assert ocp.nw == ref.nw
        assert np.array_equal(ocp.lbw, ref.lbw) and np.array_equal(ocp.ubw, ref.ubw)
        keep = _rows_without(ocp, extra)
        assert [lab for lab, k in zip(ocp.labels, keep) if k] == ref.labels
        g = np.asarray(ocp.f_g(w, par)).ravel()
        assert np.array_equal(g[keep], g_ref)          # identical expressions elsewhere
        assert np.array_equal(ocp.lbg[keep], ref.lbg) and np.array_equal(ocp.ubg[keep], ref.ubg)
        assert float(ocp.f_obj(w, par)[0]) == float(ref.f_obj(w, par)[0])


def test_double_support_phase_always_starts_at_rest(built):
    """The DS-phase structure keeps the foot on the platform, so every rule has J qdot = 0."""
    m, _ = built
    p = load_params()
    cond = make_condition("S", p.raw)
    for rule in START_STATES:
        ocp = CollocationOCP(m, cond, p.raw["ocp"], ds_phase=True, start_state=rule)
        assert ocp.labels.count("v0_foot_at_rest") == 3


def test_unknown_rule_is_an_error(built):
    m, _ = built
    p = load_params()
    with pytest.raises(ValueError, match="unknown start_state 'slide'"):
        CollocationOCP(m, make_condition("S", p.raw), p.raw["ocp"], start_state="slide")


def _sole_velocity(m, q, dq, eps=1e-5):
    """Left sole and sole-edge velocities by central differences of the model's point positions
    (independent of the NLP's Jacobian rows), platform velocity subtracted."""
    names = m.point_names
    P = lambda x: np.asarray(m.f_points(x))  # noqa: E731
    v = (P(q + eps * dq) - P(q - eps * dq)) / (2 * eps)
    rel = lambda n: v[:, names.index(n)] - np.array([dq[0], 0.0])  # noqa: E731
    return rel("sole_l"), rel("edge_l_a"), rel("edge_l_b")


@pytest.mark.parametrize("rule", ["lift_only", "free"])
def test_solution_at_t0_obeys_its_rule(built, rule):
    """S at c̄ = 0.25 (where foot_at_rest has no solution with the thesis' torques): lift_only
    leaves the foot without horizontal velocity and with no edge moving down; free is a
    relaxation, so its boundary is at least as far out (same start, a local optimum)."""
    m, ocps = built
    q_ref = G.reference_configuration(m, 0.25, "ds")
    ocp = ocps[rule]
    sol = _run_start(ocp, "interp", q_ref, 1.0, G.interpolation_guess(ocp, q_ref))
    assert sol.success, sol.status
    assert sol.defect < 1e-6
    X = ocp.unpack(sol.w)["X"]
    sole, edge_a, edge_b = _sole_velocity(m, X[:5, 0], X[5:10, 0])
    if rule == "lift_only":
        assert abs(sole[0]) < 1e-9 and abs(edge_a[0]) < 1e-9 and abs(edge_b[0]) < 1e-9
        assert min(edge_a[1], edge_b[1]) > -1e-9
    # the rule's boundary is beyond Hof's (counterbalance adds excursion)
    hof = -0.25 * m.p.bos_width_m
    assert sol.traj["rel_vel0_m_s"] / m.p.omega0_per_s < hof
