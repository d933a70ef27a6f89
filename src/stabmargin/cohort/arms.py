"""Frontal arm responses (abduction) as a kinematic overlay; sagittal arm swing is a link of
the sagittal dynamics (``dynamics.simulate_sagittal``). Each abduction angle is a damped
second-order system (the linearised arm pendulum closed by shoulder feedback) driven by a
delayed command proportional to the CoM velocity relative to the platform and by the
shoulder's own acceleration (the arm lags behind an accelerating shoulder).

    α̈ + 2ζω α̇ + ω² α = ω² (α0 + G · v_CoM(t − d)) − a_shoulder / ℓ_c

Discretised with the bilinear transform and run with ``scipy.signal.lfilter`` along time, so
all trials and both arms are filtered at once.
"""
from __future__ import annotations

import numpy as np
from scipy import signal


def _filters(natural_hz: float, damping: float, rate_hz: float):
    w = 2 * np.pi * natural_hz
    den = [1.0, 2 * damping * w, w * w]
    return signal.bilinear([w * w], den, fs=rate_hz), signal.bilinear([1.0], den, fs=rate_hz)


def second_order(u: np.ndarray, b: np.ndarray, a: np.ndarray) -> np.ndarray:
    """Filter along axis 0 starting from the steady state of the first input sample."""
    zi = signal.lfilter_zi(b, a)
    shape = (len(zi),) + (1,) * (u.ndim - 1)
    return signal.lfilter(b, a, u, axis=0, zi=zi.reshape(shape) * u[:1])[0]


def _delay(x: np.ndarray, frames: int) -> np.ndarray:
    return np.concatenate([np.repeat(x[:1], frames, axis=0), x[:-frames or None]], axis=0)


def arm_abduction(com_vel_rel: np.ndarray, shoulder_acc: dict, cfg: dict, rate_hz: float,
                  delay_frames: int, arm_com_m: float, rest_abd: float = 0.05) -> dict:
    """Shoulder abduction (rad, outward positive) of both arms.

    Parameters
    ----------
    com_vel_rel : (n, 2) CoM velocity relative to the platform, x and y (m/s).
    shoulder_acc : side -> (n, 3) shoulder acceleration in the lab (m/s²).
    cfg : the ``arms`` section of the cohort configuration.
    delay_frames : response delay in frames; arm_com_m : shoulder to arm CoM (m).

    Returns
    -------
    side -> (n,) abduction angles.
    """
    (bt, at), (ba, aa) = _filters(cfg["natural_hz"], cfg["damping_ratio"], rate_hz)
    v = _delay(com_vel_rel, delay_frames)
    abd = {}
    for side, sign in (("left", 1.0), ("right", -1.0)):
        cmd_abd = rest_abd + cfg["abd_gain_rad_per_mps"] * np.clip(-sign * v[:, 1], 0, None)
        abd[side] = (second_order(cmd_abd, bt, at)
                     - sign * second_order(shoulder_acc[side][:, 1], ba, aa) / arm_com_m)
    return abd
