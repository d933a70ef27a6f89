"""Counterbalance trial -> model coordinates -> initial guess on the collocation mesh."""
import numpy as np
import pandas as pd
import pytest

from stabmargin.fsr import guesses as G
from stabmargin.fsr.collocation import CollocationOCP
from stabmargin.fsr.conditions import make_condition
from stabmargin.fsr.model import UPRIGHT, Model
from stabmargin.fsr.parameters import load_params
from stabmargin.fsr.trial_guess import model_coordinates, trial_guess
from stabmargin.study2.fsr_trial import read_trial_coordinates, write_trial_coordinates


def skeleton(n=5, lean_rad=0.0, left_sign=1.0, platform_shift_m=0.0):
    """Frontal-plane joint centres of an upright body rotated by ``lean_rad`` about the right
    ankle (positive = towards the left, i.e. counter-clockwise seen from behind with x left)."""
    leg, pelvis, ankle_half = 0.88, 0.34, 0.035
    pts = {"ankle_right": (0.0, 0.0), "hip_right": (0.0, leg), "hip_left": (pelvis, leg),
           "ankle_left": (pelvis, 0.0), "med": (pelvis - ankle_half, 0.0)}
    c, s = np.cos(lean_rad), np.sin(lean_rad)
    out = {}
    for k, (x, z) in pts.items():
        xr, zr = c * x - s * z, s * x + c * z
        out[k] = np.tile([0.1, left_sign * xr, 0.08 + zr], (n, 1))
    shift = np.linspace(0, platform_shift_m, n)
    out["platform"] = np.column_stack([np.zeros(n), left_sign * shift, np.zeros(n)])
    return out


def coords(sk):
    return model_coordinates(sk["hip_right"], sk["hip_left"], sk["ankle_right"], sk["ankle_left"],
                             sk["med"], sk["platform"])


@pytest.mark.parametrize("left_sign", [1.0, -1.0])
def test_upright_skeleton_is_the_models_upright_posture(left_sign):
    q = coords(skeleton(left_sign=left_sign, platform_shift_m=0.26))
    assert np.abs(q[:, 1:] - UPRIGHT[1:]).max() < 1e-12
    assert q[0, 0] == 0.0 and q[-1, 0] == pytest.approx(0.26)


def test_rigid_lean_adds_the_same_angle_to_every_segment():
    a = 0.1
    q = coords(skeleton(lean_rad=a))
    assert np.abs(q[:, 1:] - (UPRIGHT[1:] + a)).max() < 1e-12


def test_coordinates_file_round_trip_and_bad_rows_named(tmp_path):
    t = np.arange(5) * 0.01
    q = coords(skeleton())
    write_trial_coordinates(t, q, tmp_path / "g.csv")
    t2, q2 = read_trial_coordinates(tmp_path / "g.csv")
    assert np.allclose(t2, t) and np.allclose(q2, q)
    df = pd.read_csv(tmp_path / "g.csv")
    df.loc[3, "phi2_rad"] = np.nan
    df.to_csv(tmp_path / "bad.csv", index=False)
    with pytest.raises(ValueError, match=r"bad.csv: non-finite values in rows \[3\]"):
        read_trial_coordinates(tmp_path / "bad.csv")


def test_trial_guess_starts_at_q_ref_on_the_mesh():
    p = load_params()
    m = Model(p)
    ocp = CollocationOCP(m, make_condition("Pmid", p.raw), p.raw["ocp"])
    q_ref = G.reference_configuration(m, 0.75, "ds")
    t = np.linspace(0, 1, 101)
    q = coords(skeleton(n=101, lean_rad=0.05, platform_shift_m=0.26))
    V = ocp.unpack(trial_guess(ocp, t, q, q_ref, tf=1.0))
    assert V["X"].shape == (18, ocp.N)
    assert np.abs(V["X"][1:5, 0] - q_ref[1:]).max() < 1e-12
    assert np.abs(V["X"][1:5, -1] - q[-1, 1:]).max() < 1e-9   # the shift has faded out
    assert V["X"][5, 0] == pytest.approx(ocp.cond.v0_m_s)     # platform from the condition
