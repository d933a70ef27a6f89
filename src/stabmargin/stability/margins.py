"""Extrapolated centre of mass, base of support, margin of stability, error metrics."""
from __future__ import annotations

import numpy as np
from scipy.spatial import ConvexHull, QhullError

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


def error_metrics(reference: np.ndarray, other: np.ndarray) -> dict[str, float]:
    """RMS and maximum of |ξ_ref − ξ_m| and Pearson's r over frames where both exist."""
    ok = ~(np.isnan(reference) | np.isnan(other))
    if ok.sum() < 3:
        return {"rms_m": np.nan, "me_m": np.nan, "r": np.nan}
    err = np.abs(reference[ok] - other[ok])
    r = np.corrcoef(reference[ok], other[ok])[0, 1]
    return {"rms_m": float(np.sqrt(np.mean(err ** 2))), "me_m": float(err.max()), "r": float(r)}


def _hull_2d(xy: np.ndarray) -> np.ndarray:
    """Indices of the convex hull of points (p, 2), counter-clockwise from the point with the
    smallest x (then y); collinear points: the two ends."""
    first = np.lexsort((xy[:, 1], xy[:, 0]))
    try:
        idx = ConvexHull(xy).vertices  # counter-clockwise in 2-D
    except QhullError:  # fewer than three non-collinear points
        return np.array([first[0], first[-1]], dtype=int)
    return np.roll(idx, -int(np.flatnonzero(idx == first[0])[0]))


def bos_convex_hull(points_m: np.ndarray) -> np.ndarray:
    """Base of support per frame: horizontal convex hull of the given (foot) points.

    Parameters
    ----------
    points_m : ndarray, shape (n_frames, p, 3)
        Foot marker positions, metres; NaN rows are ignored.

    Returns
    -------
    ndarray, shape (n_frames, p, 3)
        Hull vertices counter-clockwise seen from above (x-y plane), in their
        measured 3D positions, padded with NaN rows. Frames with fewer than three
        valid points are all NaN.
    """
    points_m = np.asarray(points_m, float)
    out = np.full_like(points_m, np.nan)
    for f, frame in enumerate(points_m):  # per frame: p is small, n is the long axis
        pts = frame[np.isfinite(frame).all(axis=1)]
        if len(pts) >= 3:
            hull = pts[_hull_2d(pts[:, :2])]
            out[f, :len(hull)] = hull
    return out
