"""Extrapolated centre of mass, base of support, margin of stability, perturbation events."""
from __future__ import annotations

import numpy as np

GRAVITY_M_S2 = 9.81

#: Axis index (lab frame) and sign of the platform motion for each perturbation direction.
DIRECTION_AXIS = {"forward": (0, 1.0), "backward": (0, -1.0), "left": (1, 1.0), "right": (1, -1.0)}
AXIS_NAMES = {0: "ap", 1: "ml"}


def eigenfrequency(leg_length_m: float, gravity_m_s2: float = GRAVITY_M_S2) -> float:
    """Inverted-pendulum eigenfrequency ω0 = sqrt(g / ℓ) in rad/s."""
    return float(np.sqrt(gravity_m_s2 / leg_length_m))


def extrapolated_com(com_m: np.ndarray, com_velocity_m_s: np.ndarray, omega0_hz: float) -> np.ndarray:
    """Hof's extrapolated CoM χ = c + ċ / ω0 (any shape; ω0 in rad/s)."""
    return com_m + com_velocity_m_s / omega0_hz


def bos_bounds(foot_markers_m: np.ndarray, axis: int) -> tuple[np.ndarray, np.ndarray]:
    """Per-frame extremes (b_min, b_max) of the BoS markers (n, k, 3) along one lab axis.

    Missing markers are ignored; a frame with none of them is NaN.
    """
    values = foot_markers_m[:, :, axis]
    seen = ~np.isnan(values).all(axis=1)
    b_min = np.full(values.shape[0], np.nan)
    b_max = np.full(values.shape[0], np.nan)
    b_min[seen] = np.nanmin(values[seen], axis=1)
    b_max[seen] = np.nanmax(values[seen], axis=1)
    return b_min, b_max


def margin_of_stability(xcom_m: np.ndarray, b_min: np.ndarray, b_max: np.ndarray) -> np.ndarray:
    """ξ = min(b_max − χ, χ − b_min): positive while the xCoM is inside the BoS (metres)."""
    return np.minimum(b_max - xcom_m, xcom_m - b_min)


def detect_onset(platform_velocity_m_s: np.ndarray, threshold_m_s: float,
                 fit_fractions: tuple[float, float] = (0.25, 0.7),
                 sustain_samples: int = 5) -> int | None:
    """Index of the perturbation onset from the platform velocity along the perturbation axis.

    The platform is taken to move once its speed exceeds ``threshold_m_s`` for ``sustain_samples``
    samples in a row (a lone sample over the threshold — noise, or the filter's edge transient —
    is not motion). Because the platform
    accelerates at a constant rate (square-wave acceleration) and a zero-lag low-pass filter
    leaves a linear ramp unchanged away from its corners, the onset is found by fitting a line to
    the rising speed between ``fit_fractions`` of the first peak and extrapolating it to zero
    speed; the filter-rounded corner near the onset (and the threshold's delay) do not bias it.
    The onset is the sample nearest that zero crossing.
    If the rise has too few samples for a fit, the threshold crossing is returned.
    Returns None if the platform never moves.
    """
    speed = np.abs(np.nan_to_num(platform_velocity_m_s, nan=0.0))
    over = speed > threshold_m_s
    sustained = np.convolve(over, np.ones(sustain_samples, int), "valid") == sustain_samples
    if not sustained.any():
        return None
    start = int(np.argmax(sustained))
    falling = np.flatnonzero(np.diff(speed[start:]) < 0)
    peak = start + (int(falling[0]) if falling.size else len(speed) - 1 - start)
    low, high = fit_fractions[0] * speed[peak], fit_fractions[1] * speed[peak]
    rise = np.arange(start, peak + 1)
    rise = rise[(speed[rise] >= low) & (speed[rise] <= high)]
    if rise.size < 3:
        return start
    slope, intercept = np.polyfit(rise, speed[rise], 1)
    return int(np.clip(round(-intercept / slope), 0, start)) if slope > 0 else start


def mos_peak_index(xcom_rel_m: np.ndarray, platform_sign: float, window: slice) -> int | None:
    """Index at which the xCoM, relative to the BoS, reaches its largest displacement opposite to
    the platform motion within ``window`` (definition ``xcom_extreme``)."""
    segment = -platform_sign * xcom_rel_m[window]
    if np.isnan(segment).all():
        return None
    return int(window.start + np.nanargmax(segment))


def peak_velocity_index(platform_velocity_m_s: np.ndarray, window: slice) -> int | None:
    """Index of the peak platform speed within ``window`` (definition ``peak_platform_velocity``)."""
    segment = np.abs(platform_velocity_m_s[window])
    if np.isnan(segment).all():
        return None
    return int(window.start + np.nanargmax(segment))


def error_metrics(reference: np.ndarray, other: np.ndarray) -> dict[str, float]:
    """RMS and maximum of |ξ_ref − ξ_m| and Pearson's r over frames where both exist."""
    ok = ~(np.isnan(reference) | np.isnan(other))
    if ok.sum() < 3:
        return {"rms_m": np.nan, "me_m": np.nan, "r": np.nan}
    err = np.abs(reference[ok] - other[ok])
    r = np.corrcoef(reference[ok], other[ok])[0, 1]
    return {"rms_m": float(np.sqrt(np.mean(err ** 2))), "me_m": float(err.max()), "r": float(r)}
