"""Foot contact from kinematics, and the base of support of the contact feet only.

A foot is in contact in a frame when its lowest marker is both near the floor and nearly still
relative to the platform (:func:`foot_contact`). The lowest marker is the one that touches: a
foot rolling over its toe (heel rising) is still in contact, and a marker set whose BoS markers
include a high one (an ankle marker) is judged by the sole's markers. Force plates, where they
exist, can decide contact instead: every function that uses contact takes it as a mask
(``contact`` arguments), and only :func:`feet_contact` computes it from markers.
"""
from __future__ import annotations

import numpy as np


def floor_height(feet_m: dict[str, np.ndarray], platform_z_m: np.ndarray | None,
                 foot_speed_m_s: dict[str, np.ndarray], speed_threshold_m_s: float) -> np.ndarray:
    """Height of the floor per frame (metres, lab z), the zero of the contact height.

    Parameters
    ----------
    feet_m : dict of side -> ndarray, shape (n, k, 3)
        BoS marker positions of each foot, metres.
    platform_z_m : ndarray, shape (n,), or None
        Height of the platform's markers (their mean) per frame; None without platform markers.
    foot_speed_m_s : dict of side -> ndarray, shape (n, k)
        Speed of each marker relative to the platform, m/s.
    speed_threshold_m_s : float
        A frame is quiet when every foot marker is slower than this.

    Returns
    -------
    ndarray, shape (n,)
        With platform markers, their height (the markers sit on the platform's surface as the
        foot markers sit on the foot, so both include a marker radius). Without, a constant:
        the median over the trial's quiet frames (all feet still) of the lowest foot-marker
        height — the median, not the minimum, so that marker noise does not lower the floor;
        a trial without a quiet frame uses all its frames.
    """
    if platform_z_m is not None:
        return np.asarray(platform_z_m, float)
    z = np.concatenate([f[..., 2] for f in feet_m.values()], axis=1)
    speed = np.concatenate(list(foot_speed_m_s.values()), axis=1)
    with np.errstate(invalid="ignore"):
        quiet = (speed < speed_threshold_m_s).all(axis=1)
    with np.errstate(all="ignore"):
        lowest = np.nanmin(np.where(np.isnan(z), np.inf, z), axis=1)
    lowest[~np.isfinite(lowest)] = np.nan
    pool = lowest[quiet & np.isfinite(lowest)]
    if pool.size == 0:
        pool = lowest[np.isfinite(lowest)]
    return np.full(len(z), float(np.median(pool)) if pool.size else np.nan)


def foot_contact(foot_m: np.ndarray, speed_m_s: np.ndarray, floor_z_m: np.ndarray,
                 height_threshold_m: float, speed_threshold_m_s: float) -> np.ndarray:
    """Contact flags of one foot per frame.

    Parameters
    ----------
    foot_m : ndarray, shape (n, k, 3)
        The foot's BoS marker positions, metres (NaN where unseen).
    speed_m_s : ndarray, shape (n, k)
        Each marker's speed relative to the platform, m/s.
    floor_z_m : ndarray, shape (n,)
        Floor height, metres (:func:`floor_height`).
    height_threshold_m, speed_threshold_m_s : float
        The foot is in contact when its lowest marker is less than ``height_threshold_m`` above
        the floor and slower than ``speed_threshold_m_s``.

    Returns
    -------
    ndarray of bool, shape (n,)
        A frame whose lowest marker's height or speed is unknown (platform unseen, the speed's
        edge sample) keeps the foot in contact if any of its markers is seen: the BoS then falls
        back to the thesis' all-markers definition rather than losing a foot for want of data.
        A frame with none of the foot's markers is False (the foot adds nothing to the BoS).
    """
    height = foot_m[..., 2] - np.asarray(floor_z_m, float)[:, None]
    seen = np.isfinite(foot_m).all(axis=-1)
    n = len(height)
    out = np.zeros(n, bool)
    any_seen = seen.any(axis=1)
    low = np.argmin(np.where(seen, foot_m[..., 2], np.inf), axis=1)
    h = height[np.arange(n), low]
    s = np.asarray(speed_m_s, float)[np.arange(n), low]
    known = any_seen & np.isfinite(h) & np.isfinite(s)
    out[known] = (h[known] < height_threshold_m) & (s[known] < speed_threshold_m_s)
    out[any_seen & ~known] = True
    return out


def contact_points(feet_m: dict[str, np.ndarray], contact: dict[str, np.ndarray]) -> np.ndarray:
    """The BoS markers of the feet in contact, per frame.

    Parameters
    ----------
    feet_m : dict of side -> ndarray, shape (n, k_side, 3)
        BoS markers of each foot, metres.
    contact : dict of side -> ndarray of bool, shape (n,)
        Contact flags (from :func:`foot_contact`, force plates, or any other source).

    Returns
    -------
    ndarray, shape (n, sum k_side, 3)
        The feet's markers side by side, NaN in the frames where that foot is not in contact
        (so :func:`stabmargin.stability.margins.bos_bounds` and ``bos_convex_hull`` ignore them).
    """
    parts = []
    for side, foot in feet_m.items():
        mask = np.asarray(contact[side], bool)[:, None, None]
        parts.append(np.where(mask, foot, np.nan))
    return np.concatenate(parts, axis=1)


def _inside_outline(points_xy: np.ndarray, outline_xy: np.ndarray) -> np.ndarray:
    """Whether each point (..., k, 2) lies in (or on) a convex quadrilateral (..., 4, 2) given by
    its corners in any order (sorted here by angle about their centre)."""
    centre = outline_xy.mean(axis=-2, keepdims=True)
    angle = np.arctan2(outline_xy[..., 1] - centre[..., 1], outline_xy[..., 0] - centre[..., 0])
    ordered = np.take_along_axis(outline_xy, np.argsort(angle, axis=-1)[..., None], axis=-2)
    a = ordered[..., None, :, :]                              # (..., 1, 4, 2)
    ab = np.roll(ordered, -1, axis=-2)[..., None, :, :] - a    # edges, counter-clockwise
    ap = points_xy[..., :, None, :] - a                        # (..., k, 4, 2)
    with np.errstate(invalid="ignore"):
        cross = ab[..., 0] * ap[..., 1] - ab[..., 1] * ap[..., 0]
        return (cross >= 0).all(axis=-1)


def plate_contact(feet_m: dict[str, np.ndarray], marker_contact: dict[str, np.ndarray],
                  plate_loaded: np.ndarray, plate_corners_m: np.ndarray
                  ) -> tuple[dict[str, np.ndarray], dict[str, np.ndarray]]:
    """Contact flags where force plates decide them, the markers' flags elsewhere.

    A plate decides a foot's contact in a frame only while no marker of any other foot is over
    it (else its force would be shared), and then:

    - the foot is on the plate (every seen BoS marker of the foot inside the plate's horizontal
      outline): in contact if and only if the plate is loaded;
    - the foot is across the plate's edge (some of its markers over it) and the plate is loaded:
      in contact (the load is this foot's); unloaded, it says nothing (the foot may stand on
      the floor beside it), and the markers decide.

    In every other frame (no plate under the foot, both feet over one plate, no marker of the
    foot seen) the marker flags stand.

    Parameters
    ----------
    feet_m : dict of side -> ndarray, shape (n, k_side, 3)
        BoS markers of each foot, metres (NaN where unseen).
    marker_contact : dict of side -> ndarray of bool, shape (n,)
        Contact flags from the markers (:func:`foot_contact`).
    plate_loaded : ndarray of bool, shape (n, n_plates)
        Vertical force at or above the threshold, per plate.
    plate_corners_m : ndarray, shape (n_plates, 4, 3) or (n, n_plates, 4, 3)
        Corners of each plate's surface, metres, fixed or per frame (a plate on a moving
        platform).

    Returns
    -------
    contact : dict of side -> ndarray of bool, shape (n,)
    decided : dict of side -> ndarray of bool, shape (n,)
        Frames in which a plate decided that foot's contact.
    """
    loaded = np.asarray(plate_loaded, bool)
    n, n_plates = loaded.shape
    corners = np.asarray(plate_corners_m, float)[..., :2]
    corners = corners[None] if corners.ndim == 3 else corners   # fixed plates: one outline
    on, touches = {}, {}
    for side, foot in feet_m.items():
        seen = np.isfinite(foot).all(axis=-1)                                  # (n, k)
        inside = _inside_outline(foot[:, None, :, :2], corners) & seen[:, None, :]  # (n, p, k)
        touches[side] = inside.any(axis=-1)
        on[side] = seen.any(axis=-1)[:, None] & (inside | ~seen[:, None, :]).all(axis=-1)
    contact, decided = {}, {}
    for side in feet_m:
        others = [touches[s] for s in feet_m if s != side]
        shared = np.any(others, axis=0) if others else np.zeros((n, n_plates), bool)
        decides = (on[side] | (touches[side] & loaded)) & ~shared              # (n, p)
        decided[side] = decides.any(axis=1)
        contact[side] = np.where(decided[side], (decides & loaded).any(axis=1),
                                 np.asarray(marker_contact[side], bool))
    return contact, decided
