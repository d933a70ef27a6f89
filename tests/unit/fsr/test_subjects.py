"""Subject-specific FSR: the scaling rules and the generic body as a fixed point."""
import numpy as np
import pandas as pd
import pytest

from stabmargin.fsr.parameters import params_from_dict, read_model_config
from stabmargin.fsr.subjects import generic_body, scaled_model, subject_overrides
from stabmargin.study2.subject_bodies import stance_bos_width_m


@pytest.fixture(scope="module")
def cfg():
    return read_model_config(overrides={"fsr.starts_per_point": 1})


def test_the_generic_body_scales_to_itself(cfg):
    a, b = params_from_dict(cfg), params_from_dict(scaled_model(cfg, generic_body(cfg), "P00"))
    for name in ("m", "length", "lc", "inertia", "stiffness", "torque_max"):
        np.testing.assert_allclose(getattr(b, name), getattr(a, name), rtol=1e-12, err_msg=name)
    assert b.bos_width_m == pytest.approx(a.bos_width_m, rel=1e-12)
    assert (b.omega0_per_s, b.com_height_m) == pytest.approx((a.omega0_per_s, a.com_height_m))


def test_a_participant_scaled_to_the_generic_body_reproduces_the_generic_fsr(cfg):
    """Solved through the same path as the workflow's jobs (scaled model, same starts)."""
    from stabmargin.fsr.sweep import solve_condition
    generic = solve_condition("Pmid", cfg, cbars=[1.0])
    own = solve_condition("Pmid", scaled_model(cfg, generic_body(cfg), "P00"), cbars=[1.0])
    assert generic[0]["success"] and own[0]["success"]
    assert own[0]["boundary_m"] == pytest.approx(generic[0]["boundary_m"], abs=1e-9)
    assert own[0]["iterations"] == generic[0]["iterations"]


def test_scaling_rules(cfg):
    """Lengths follow the height, masses and torques the mass, the legs the trochanteric height,
    the hip width the stance BoS width (ankles under the hips: ℓ_B = hips + one foot)."""
    body = {"height_m": 1.62, "mass_kg": 58.0, "trochanteric_height_m": 0.84,
            "bos_width_m": 0.30, "omega0_per_s": 2.95}
    p, g = params_from_dict(scaled_model(cfg, body, "P01")), params_from_dict(cfg)
    assert p.bos_width_m == pytest.approx(0.30)
    assert p.foot_width_m == pytest.approx(g.foot_width_m * 1.62 / 1.80)
    assert p.length[3] == pytest.approx(0.84 - g.ankle_height_m * 1.62 / 1.80)   # ankle -> hip
    np.testing.assert_allclose(p.m[2:], g.m[2:] * 58.0 / 75.0)
    np.testing.assert_allclose(p.torque_max, g.torque_max * 58.0 / 75.0)
    assert p.omega0_per_s == 2.95 and p.com_height_m == pytest.approx(1.01 * 0.9)
    with pytest.raises(ValueError, match="P09: BoS width 0.120 m leaves a hip width"):
        subject_overrides(cfg, {**body, "bos_width_m": 0.12}, "P09")
    with pytest.raises(ValueError, match="P09: no mass_kg"):
        subject_overrides(cfg, {**body, "mass_kg": np.nan}, "P09")


def test_the_stance_width_is_the_lateral_edges_distance_before_onset():
    t = np.arange(0, 2, 0.01)
    right = np.where(t < 1.0, -0.16, -0.40)     # the right foot steps away after the onset
    ts = pd.DataFrame({"frame": np.arange(len(t)), "time_s": t, "lateral_right_y_m": right,
                       "lateral_left_y_m": 0.15})
    assert stance_bos_width_m(ts, 99, 0.1) == pytest.approx(0.31)
