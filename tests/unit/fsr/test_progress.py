"""Early dismissal of hopeless starts (fsr/progress.py): stops only starts that make no progress,
leaves the iterates of the others untouched, and a dismissed start is reported as failed."""
import casadi as ca
import numpy as np
import pytest

from stabmargin.fsr import guesses as G
from stabmargin.fsr.collocation import CollocationOCP
from stabmargin.fsr.conditions import make_condition
from stabmargin.fsr.model import Model
from stabmargin.fsr.parameters import load_params
from stabmargin.fsr.progress import DISMISSED, ProgressRule


def _solver(lbg, ubg, rule=None):
    x = ca.SX.sym("x", 2)
    p = ca.SX.sym("p", 1)
    nlp = {"x": x, "p": p, "f": (1 - x[0]) ** 2 + 100 * (x[1] - x[0] ** 2) ** 2,
           "g": ca.vertcat(x[0] ** 2 + x[1] ** 2 - p)}
    opts = {"ipopt": {"print_level": 0}, "print_time": False}
    if rule is not None:
        opts["iteration_callback"] = rule
    return ca.nlpsol("s", "ipopt", nlp, opts)


def test_a_converging_start_keeps_its_iterates():
    """Rosenbrock on a disc of radius^2 = 0.5: the same iterations and solution with the rule."""
    rule = ProgressRule("r", 2, 1, 1, [-np.inf], [0.0], after_iterations=3, violation_below=10.0)
    plain, watched = _solver([-np.inf], [0.0]), _solver([-np.inf], [0.0], rule)
    a = plain(x0=[-1.0, 1.5], p=0.5, lbg=-np.inf, ubg=0.0)
    b = watched(x0=[-1.0, 1.5], p=0.5, lbg=-np.inf, ubg=0.0)
    assert watched.stats()["return_status"] == "Solve_Succeeded"
    assert watched.stats()["iter_count"] == plain.stats()["iter_count"]
    assert np.allclose(a["x"].full(), b["x"].full(), rtol=0, atol=1e-12)
    assert not rule.dismissed and rule.calls == plain.stats()["iter_count"] + 1


def test_an_infeasible_start_is_stopped_at_the_stated_iteration():
    """x0^2 + x1^2 = -1 has no solution: the violation never falls below 0.5."""
    rule = ProgressRule("r", 2, 1, 1, [0.0], [0.0], after_iterations=5, violation_below=0.5)
    s = _solver([0.0], [0.0], rule)
    s(x0=[1.0, 1.0], p=-1.0, lbg=0.0, ubg=0.0)
    assert s.stats()["return_status"] == "User_Requested_Stop"
    assert rule.dismissed and rule.calls == 6  # iterations 0..5
    assert rule.smallest_violation >= 1.0 - 1e-9  # |x|^2 + 1 >= 1 everywhere


@pytest.fixture(scope="module")
def ds_phase():
    p = load_params()
    cfg = dict(p.raw["ocp"], ds_phase_dismissal={"after_iterations": 30, "violation_below": 1.0})
    m = Model(p)
    return m, CollocationOCP(m, make_condition("S", p.raw), cfg, ds_phase=True)


def test_a_hopeless_double_support_start_is_failed_not_used(ds_phase):
    """S at cbar = 0 from the interpolation guess, a start that never converges (issue 14's
    histories): dismissed after 30 iterations, reported failed with its smallest violation."""
    m, ocp = ds_phase
    q_ref = G.reference_configuration(m, 0.0, "ds")
    sol = ocp.solve(G.interpolation_guess(ocp, q_ref), q_ref, 1.0, "ds:interp0")
    assert sol.status.startswith(DISMISSED), sol.status
    assert not sol.success
    assert sol.iterations <= 31
    assert ocp.progress.smallest_violation > 1.0
    assert sol.max_violation > 1e-3  # the point really is far from feasible


def test_lift_off_structure_has_no_rule():
    p = load_params()
    cfg = dict(p.raw["ocp"], ds_phase_dismissal={"after_iterations": 30, "violation_below": 1.0})
    ocp = CollocationOCP(Model(p), make_condition("S", p.raw), cfg)
    assert ocp.progress is None
