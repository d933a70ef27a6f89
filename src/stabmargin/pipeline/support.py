"""Foot contact and the base of support of one trial (issue 19), beside ``pipeline.trial``.

Contact is decided once per trial, from the filtered foot markers (``stability.contact``), or
given by the caller; where a force plate lies under one foot, the plate decides
(:func:`plates_decide_contact`). Every BoS of the trial — the per-axis
extremes behind MoS_AP/ML, the convex hull behind MoS_hull, the recordings' outline — is built
from the markers of the feet in contact only.
"""
from __future__ import annotations

import numpy as np

from stabmargin.kinematics.filtering import central_difference
from stabmargin.kinematics.forceplates import plate_shift
from stabmargin.stability import contact as ct


def trial_contact(feet_m: dict[str, np.ndarray], platform_m: np.ndarray,
                  platform_velocity_m_s: np.ndarray, has_platform: bool, rate_hz: float,
                  height_threshold_m: float, speed_threshold_m_s: float,
                  contact: dict[str, np.ndarray] | None = None,
                  floor_z_m: float | None = None, support_moves: bool = False
                  ) -> tuple[dict[str, np.ndarray], np.ndarray]:
    """Contact flags per foot (side -> (n,) bool) and the floor height (n,) m of one trial.

    ``contact``, if given, decides instead of the markers (one (n,) bool array per side of
    ``feet_m``; e.g. from force plates): it is checked and returned as it is. ``floor_z_m``,
    if given, is the floor height of a trial without platform markers (measured in the
    participant's static trial, :func:`static_floor`); the platform markers, where there are
    any, always decide. Without either, the floor is measured in the trial's own quiet frames
    (``stability.contact.floor_height``). ``support_moves`` (a perturbation trial) without
    platform markers: contact is judged by the height alone, the feet's speed relative to the
    moving platform being unknown; on a still floor (gait, quiet stance) the lab speed is it.
    """
    n = len(platform_m)
    speed = {side: np.linalg.norm(central_difference(f.reshape(n, -1), rate_hz).reshape(f.shape)
                                  - platform_velocity_m_s[:, None, :], axis=-1)
             for side, f in feet_m.items()}
    if not has_platform and floor_z_m is not None:
        floor = np.full(n, float(floor_z_m))
    else:
        floor = ct.floor_height(feet_m, platform_m[:, 2] if has_platform else None, speed,
                                speed_threshold_m_s)
    if contact is not None:
        out = {}
        for side in feet_m:
            mask = np.asarray(contact.get(side, ()), bool)
            if mask.shape != (n,):
                raise ValueError(f"contact of the {side} foot: expected {n} flags, got "
                                 f"shape {mask.shape}")
            out[side] = mask
        return out, floor
    # without platform markers a foot riding a moving platform moves at the platform's
    # (unknown) speed: only the height can tell contact, the speed criterion is left out
    contact_speed = np.inf if support_moves and not has_platform else speed_threshold_m_s
    return {side: ct.foot_contact(f, speed[side], floor, height_threshold_m, contact_speed)
            for side, f in feet_m.items()}, floor


def hull_window(mos_hull_m: np.ndarray, window: slice, first_frame: int, rate_hz: float) -> dict:
    """MoS_hull's minimum in the analysis window ``window`` (sample indices from the onset):
    ``mos_hull_window_min_m``, its ``_frame`` (C3D frame) and ``_time_s`` (after the onset).
    NaN (and None) if MoS_hull is missing in any frame of the window, where the minimum
    could fall."""
    values = mos_hull_m[window]
    if values.size == 0 or np.isnan(values).any():
        return {"mos_hull_window_min_m": np.nan, "mos_hull_window_min_frame": None,
                "mos_hull_window_min_time_s": np.nan}
    i = int(np.argmin(values))
    return {"mos_hull_window_min_m": float(values[i]),
            "mos_hull_window_min_frame": first_frame + window.start + i,
            "mos_hull_window_min_time_s": i / rate_hz}


def hull_summary(mos_hull_m: np.ndarray, rate_hz: float) -> dict:
    """Whole-trial MoS_hull: ``mos_hull_min_m`` (NaN-safe, as the AP/ML whole-trial minima) and
    ``mos_hull_min_time_s`` (from the trial's first frame, as ``time_s`` of the time series)."""
    if not np.isfinite(mos_hull_m).any():
        return {"mos_hull_min_m": np.nan, "mos_hull_min_time_s": np.nan}
    i = int(np.nanargmin(mos_hull_m))
    return {"mos_hull_min_m": float(mos_hull_m[i]), "mos_hull_min_time_s": i / rate_hz}


def plates_decide_contact(feet_m: dict[str, np.ndarray], contact: dict[str, np.ndarray],
                          plates, table, section: dict, platform_m: np.ndarray
                          ) -> tuple[dict[str, np.ndarray], dict]:
    """One trial's contact flags with the force plates deciding where one foot stands on a plate
    (``stability.contact.plate_contact``; ``force_plates.contact_from_plates``), and the QC
    counts per side: ``contact_plate_frames_<side>`` (frames decided by a plate) and
    ``contact_plate_agree_frames_<side>`` (of those, frames where the marker rule agrees).

    ``plates``: the trial's ``ForcePlateData`` (or None); ``table``: its rows of the
    ``forceplates`` table (frame × plate, with ``loaded``); ``contact``: the markers' flags."""
    counts = {f"contact_plate_{what}_frames_{side}": 0 for side in feet_m
              for what in ("decided", "agree")}
    if plates is None or plates.n_plates == 0 or not section["contact_from_plates"]:
        return contact, counts
    n = len(platform_m)
    loaded = table["loaded"].to_numpy(bool).reshape(n, plates.n_plates)
    corners = plates.corners_m
    if section["move_with_platform"]:
        corners = corners[None] + plate_shift(platform_m)[:, None, None, :]
    flags, decided = ct.plate_contact(feet_m, contact, loaded, corners)
    for side in feet_m:
        counts[f"contact_plate_decided_frames_{side}"] = int(decided[side].sum())
        counts[f"contact_plate_agree_frames_{side}"] = int(
            (decided[side] & (flags[side] == np.asarray(contact[side], bool))).sum())
    return flags, counts
