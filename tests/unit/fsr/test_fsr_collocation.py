"""Collocation NLP of one FSR point: convergence, defects, terminal constraints, re-simulation."""
import numpy as np
import pytest

from stabmargin.fsr import guesses as G
from stabmargin.fsr.collocation import CollocationOCP
from stabmargin.fsr.conditions import make_condition
from stabmargin.fsr.model import Model
from stabmargin.fsr.parameters import load_params
from stabmargin.fsr.verify import explicit_defects, local_resimulation_error, resimulate


@pytest.fixture(scope="module")
def solved():
    p = load_params()
    m = Model(p)
    ocp = CollocationOCP(m, make_condition("S", p.raw), p.raw["ocp"])
    q_ref = G.reference_configuration(m, 0.75, "ds")
    sol = ocp.solve(G.interpolation_guess(ocp, q_ref), q_ref, 1.0, "interp")
    return m, ocp, q_ref, sol


def test_solver_converged_and_status_checked(solved):
    _, _, _, sol = solved
    assert sol.status == "Solve_Succeeded" and sol.success
    assert sol.max_violation < 1e-6


def test_defects_with_explicit_dynamics(solved):
    _, ocp, _, sol = solved
    assert explicit_defects(ocp, sol.w) < 1e-6


def test_initial_and_terminal_constraints(solved):
    m, ocp, q_ref, sol = solved
    p = m.p
    V = ocp.unpack(sol.w)
    X = V["X"]
    assert np.allclose(X[:5, 0], q_ref, atol=1e-8)
    assert np.abs(np.asarray(m.f_J(X[:5, 0])) @ X[5:10, 0]).max() < 1e-7   # J qdot = 0 at t0
    last = len(ocp.mesh) - 1
    ddq = np.concatenate([[ocp.mesh[-1].acc], V[f"A{last}"][:, -1]])
    c, cd, cdd = (np.asarray(v).ravel() for v in m.f_com(X[:5, -1], X[5:10, -1], ddq))
    half = p.foot_width_m / 2
    assert abs(c[0] - X[0, -1]) <= half - 1e-3 + 1e-8          # CoM inside the right foot
    assert np.abs(cd - [X[5, -1], 0]).max() < 1e-7              # at rest with the platform
    assert np.abs(cdd - [ocp.mesh[-1].acc, 0]).max() < 1e-6
    assert 0.5 - 1e-9 <= sol.traj["tf"] <= 2.0 + 1e-9
    # the boundary found lies on the rightward side
    assert sol.traj["rel_vel0_m_s"] < 0


def test_resimulation_reproduces_com_path(solved):
    _, ocp, _, sol = solved
    r = resimulate(ocp, sol.w)
    assert r["success"]
    local = local_resimulation_error(ocp, sol.w)
    err = np.linalg.norm(r["com_nlp"] - r["com_sim"], axis=1)
    early = r["t"] <= 0.1
    print(f"\nre-simulation CoM error: per interval {local * 1e3:.2f} mm; open loop from t0: "
          f"{err[early].max() * 1e3:.1f} mm over 0.1 s, {r['max_error_m'] * 1e3:.0f} mm over "
          f"{r['t'][-1]:.2f} s (unstable body, error grows ~exp(t/0.2 s))")
    assert local < 2e-3
    assert err[early].max() < 0.01


def test_failure_is_reported_not_used(solved):
    m, _, q_ref, _ = solved
    cfg = load_params().raw
    cfg["ocp"]["ipopt"]["max_iter"] = 3
    ocp = CollocationOCP(m, make_condition("S", cfg), cfg["ocp"])
    sol = ocp.solve(G.interpolation_guess(ocp, q_ref), q_ref, 1.0, "interp")
    assert not sol.success and sol.status == "Maximum_Iterations_Exceeded"


def test_joint_coordinates_round_trip_and_bound_the_ranges_of_motion(solved):
    """Stored X rows are the model's joint angles/rates; the solution respects ROM and vmax."""
    from stabmargin.fsr.model import relative_angles, relative_rates
    m, ocp, _, sol = solved
    V = ocp.unpack(sol.w)
    assert np.abs(ocp.pack(V) - sol.w).max() < 1e-12
    off, (r, c) = ocp.blocks["X"]
    Z = sol.w[off: off + r * c].reshape((r, c), order="F")
    theta = np.hstack([np.asarray(relative_angles(x)) for x in V["X"][:5].T])
    rates = np.hstack([np.asarray(relative_rates(x)) for x in V["X"][5:10].T])
    assert np.abs(Z[1:5] - theta).max() < 1e-12 and np.abs(Z[6:10] - rates).max() < 1e-12
    tol = 1e-7  # IPOPT's bound_relax_factor
    assert (theta >= m.p.rom_lo[:, None] - tol).all() and (theta <= m.p.rom_hi[:, None] + tol).all()
    vmax = ocp.cfg["joint_velocity_max_rad_s"]
    assert np.abs(rates).max() <= vmax + tol
