"""The time-resolved FSR: its conditions, chains, interpolant and the trial's platform time."""
import numpy as np
import pandas as pd
import pytest

from stabmargin.fsr.conditions import make_condition, perturbation_instant, surface_instants
from stabmargin.fsr.continuous import BoundarySurface, pchip_unbridged
from stabmargin.fsr.parameters import read_model_config
from stabmargin.fsr.surface import anchor_chain, anchor_times
from stabmargin.study2.xi_series import platform_time


@pytest.fixture(scope="module")
def cfg():
    return read_model_config()


def test_an_instant_continues_the_waveform_exactly(cfg):
    """At every instant the condition's platform, integrated from that instant, is the full
    waveform's platform shifted by it (the thesis' waveform: 2.9 m/s² to 0.87 m/s and back)."""
    full = perturbation_instant(0.0, cfg)
    for tau in surface_instants(cfg):
        cond = perturbation_instant(tau, cfg)
        x0, v0 = full.platform_state(tau)
        for dt in (0.0, 0.07, 0.2, 0.45, 1.0):
            x, v = full.platform_state(tau + dt)
            xc, vc = cond.platform_state(dt)
            assert vc == pytest.approx(v, abs=1e-12), (tau, dt)
            assert xc == pytest.approx(x - x0, abs=1e-12), (tau, dt)
    assert full.platform_state(0.3)[1] == pytest.approx(0.87)   # the peak velocity
    assert full.platform_state(0.6)[1] == pytest.approx(0.0, abs=1e-12)


def test_p1_and_p2_are_the_pmid_and_ppeak_conditions(cfg):
    anchors = anchor_times(cfg)
    for name, condition in (("P1", "Pmid"), ("P2", "Ppeak")):
        at, thesis = perturbation_instant(anchors[name], cfg), make_condition(condition, cfg)
        assert (at.v0_m_s, at.pieces, at.initial_contact) == \
            (thesis.v0_m_s, thesis.pieces, thesis.initial_contact)
    end = perturbation_instant(0.6, cfg)   # the platform at rest: the S condition
    assert (end.v0_m_s, end.pieces) == (0.0, ())


def test_the_instants_and_chains_cover_the_waveform_once(cfg):
    instants = surface_instants(cfg)
    assert len(instants) == 13 and instants[0] == 0.0 and instants[-1] == pytest.approx(0.6)
    chains = [anchor_chain(cfg, a) for a in ("P1", "P2")]
    assert sorted(chains[0] + chains[1]) == instants
    assert chains[0][0] == pytest.approx(0.15) and chains[1][0] == pytest.approx(0.3)
    # outwards from the anchor: each instant follows its neighbour nearer the anchor
    assert chains[0] == pytest.approx([0.15, 0.1, 0.05, 0.0, 0.2])
    coarse = read_model_config(overrides={"fsr.surface.step_s": 0.2})
    assert surface_instants(coarse) == pytest.approx([0.0, 0.15, 0.2, 0.3, 0.4, 0.6])


def test_pchip_never_bridges_or_extrapolates_a_failed_point():
    x = np.array([0.0, 0.25, 0.5, 0.75, 1.0])
    y = np.array([1.0, 2.0, np.nan, 4.0, 5.0])
    xq = np.linspace(0, 1, 101)
    out = pchip_unbridged(x, y)(xq)
    assert np.isnan(out[(xq > 0.25) & (xq < 0.75)]).all()
    assert np.isfinite(out[(xq <= 0.25) | (xq >= 0.75)]).all()
    assert out[xq == 0.25] == pytest.approx(2.0)
    linear = pchip_unbridged(x[:2], y[:2])(np.array([0.1, 0.3]))
    assert linear[0] == pytest.approx(1.4) and np.isnan(linear[1])


def _points(f, instants, cbars, failed=()):
    return pd.DataFrame([{"platform_time_s": t, "cbar": c, "boundary_m": f(c, t),
                          "success": (t, c) not in failed} for t in instants for c in cbars])


def test_the_surface_reproduces_a_surface_that_pchip_represents_exactly():
    """A boundary linear in c̄ and in t (which PCHIP reproduces) is returned exactly between
    the points, at any (c̄, t)."""
    f = lambda c, t: -0.1 - 0.4 * c - 0.5 * t + 0.3 * c * t   # noqa: E731
    s = BoundarySurface(_points(f, [0.0, 0.15, 0.3, 0.45, 0.6], [0, 0.25, 0.5, 0.75, 1]))
    c, t = np.array([0.0, 0.33, 0.5, 0.91, 1.0]), np.array([0.0, 0.07, 0.3, 0.52, 0.6])
    np.testing.assert_allclose(s(c, t), f(c, t), atol=1e-12)
    # after the end of the deceleration the platform stays at rest: the last instant holds
    np.testing.assert_allclose(s(c, np.full(5, 2.0)), f(c, 0.6), atol=1e-12)
    assert np.isnan(s(np.array([1.2, -0.1]), np.array([0.1, 0.1]))).all()


def test_the_surface_is_undefined_around_a_failed_point():
    f = lambda c, t: -c - t   # noqa: E731
    s = BoundarySurface(_points(f, [0.0, 0.15, 0.3], [0, 0.5, 1], failed={(0.15, 0.5)}))
    assert np.isnan(s(np.array([0.5, 0.3, 0.7]), np.array([0.15, 0.15, 0.1]))).all()
    assert np.isfinite(s(np.array([0.0, 1.0, 0.5]), np.array([0.1, 0.2, 0.0]))).all()


def test_the_trials_platform_time_maps_its_events_onto_the_models():
    t = np.arange(0, 2.0, 0.01)
    tau = platform_time(t, onset=50, p1=67, p2=82, t_p1_s=0.15, t_p2_s=0.3, end_s=0.6)
    assert tau[:51].max() == 0.0
    assert tau[67] == pytest.approx(0.15) and tau[82] == pytest.approx(0.3)
    assert tau[92] == pytest.approx(0.4) and tau[-1] == pytest.approx(0.6)
    assert (np.diff(tau) >= 0).all()


def test_xi_series_at_p1_and_p2_equals_the_event_based_xi():
    """On a synthetic trial (the exact square-wave platform, a CoM drifting left of centre at a
    rightward speed) ξ(t) at the P1 and P2 frames equals the event-based ξ with Pmid and Ppeak,
    when the surface's P1/P2 instants hold the Pmid/Ppeak points (as the workflow's do)."""
    from stabmargin.fsr.continuous import continuous_fsr
    from stabmargin.study2.analysis import trial_mos_rows
    from stabmargin.study2.xi_series import trial_xi_series
    t = np.arange(0, 3.0, 0.01)
    onset, tau = 100, t - 1.0   # the exact square wave: 2.9 m/s² to 0.87 m/s and back
    v_platform = np.where(tau < 0, 0.0, np.where(tau < 0.3, 2.9 * tau,
                          np.where(tau < 0.6, 0.87 - 2.9 * (tau - 0.3), 0.0)))
    n = len(t)
    l_b_model, omega0 = 0.443, 2.8
    cbars = [0.0, 0.25, 0.5, 0.75, 1.0]
    f = {"Pmid": lambda c: -0.03 - 0.48 * c, "Ppeak": lambda c: -0.22 - 0.47 * c ** 1.1,
         "S": lambda c: -0.25 * c}
    points = [{"condition": k, "bound": "upper", "cbar": c, "boundary_m": fk(c), "success": True}
              for k, fk in f.items() for c in cbars]
    cont = continuous_fsr(points, l_b_model)
    wide = pd.DataFrame(cont).assign(l_B_m=l_b_model)
    # the long table the lateral analysis reads (study2.analysis.read_continuous_fsr)
    fsr = wide.melt(id_vars=["cbar", "l_B_m"], var_name="condition", value_name="boundary_m")
    fsr = fsr.rename(columns={"cbar": "c_bar", "l_B_m": "l_b_m"})
    fsr = fsr[fsr["condition"] != "Hof"]
    instants = {0.0: lambda c: -0.1 * c, 0.15: f["Pmid"], 0.3: f["Ppeak"], 0.6: f["S"]}
    surface_points = pd.DataFrame([{"platform_time_s": tau, "cbar": c, "boundary_m": g(c),
                                    "success": True} for tau, g in instants.items() for c in cbars])
    surface = BoundarySurface(surface_points, 0.01)
    right, left = -0.21, 0.21
    ts = pd.DataFrame({"frame": np.arange(n) + 1, "time_s": t,
                       "com_y_m": 0.05 - 0.03 * np.clip(t - 1.0, 0, None),
                       "com_vy_rel_m_s": -0.3 - 0.1 * np.sin(3 * t),
                       "lateral_right_y_m": right, "lateral_left_y_m": left,
                       "platform_vy_m_s": v_platform, "bos_ml_min_m": right, "platform_y_m": 0.0})
    ids = {"start_state": "free", "participant": "P01", "trial": "left_large_1"}
    rows, _ = trial_mos_rows(ts, fsr, omega0, onset + 1, 2.0, 0.03, ids)
    series = trial_xi_series(ts, surface, l_b_model, omega0, onset + 1, 2.0,
                             {"P1": 0.15, "P2": 0.3}, 0.6, {**ids, "strategy": "fBoS"})
    for event, model in (("P1", "Pmid"), ("P2", "Ppeak")):
        want = [r for r in rows if r["event"] == event and r["fsr_model"] == model][0]
        got = series[series["event"] == event].iloc[0]
        assert got["frame"] == want["frame"]
        assert np.isfinite(want["mos_cm"])
        assert got["xi_cm"] == pytest.approx(want["mos_cm"], abs=1e-9), event
    # between and after the events the surface moves ξ away from the S-only value
    assert series["xi_cm"].notna().all() and series["xi_cm"].std() > 0.1
