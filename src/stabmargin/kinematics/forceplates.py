"""Force-plate signals at the marker rate: filtering, resampling, plate inertia, centre of pressure.

Input is what :func:`stabmargin.io.forceplates.read_force_plates` gives (analog rate, lab frame,
SI units, moments about each plate's surface centre); this module touches no file.

Order of the steps, and why:

1. Zero-lag Butterworth low-pass at the analog rate (:func:`..filtering.lowpass`, the markers'
   filter), cut-off below half the marker rate.
2. Resampling to the marker rate by keeping the first analog sample of every marker frame — the
   sample a C3D file records synchronously with the frame, so no time shift is introduced (an
   average of a frame's samples would lag by (k − 1)/(2k) of a frame). Decimation folds every
   frequency above the marker Nyquist frequency f_N onto the band below it; step 1 is what keeps
   that folded power small: the double-pass Butterworth of total order N has gain
   1 / (1 + (f/f_c)^N) (single-pass −3 dB at f_c), so with f_c = 6 Hz, N = 4 and 100 Hz markers
   everything above f_N = 50 Hz is attenuated by 37 dB or more before it is folded.
   A cut-off at or above f_N is refused.
3. For plates carried by the platform, the inertia of the plate's top (above the transducers):
   the transducers also push the top along with the platform, so the measured ground reaction
   force exceeds the one on the person by m·a. Subtracted: F = F_meas − m a, and, with the
   top's centre of mass a depth h below the surface centre (r = (0, 0, −h)),
   M = M_meas − r × (m a). An approximation: rigid top, platform translating without rotation,
   acceleration a from the platform markers (their filter, three-point differences twice).
   The plate's surface centre moves with the platform (its FORCE_PLATFORM corners are taken as
   those of the first frame in which the platform is seen).
4. Centre of pressure in the plane of the surface through its centre c:
   CoP = c + (−M_y / F_z, M_x / F_z, 0), NaN where F_z is below the threshold (the division
   would turn transducer noise into metres of CoP).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from stabmargin.kinematics.filtering import central_difference, lowpass


@dataclass(frozen=True)
class PlateSettings:
    """Force-plate processing settings (config section ``force_plates``; defaults in the schema)."""

    cutoff_hz: float
    filter_order: int
    cop_threshold_n: float
    moving: bool
    top_mass_kg: float
    top_com_depth_m: float

    @classmethod
    def from_config(cls, section: dict) -> "PlateSettings":
        return cls(float(section["cutoff_hz"]), int(section["filter_order"]),
                   float(section["cop_threshold_n"]), bool(section["move_with_platform"]),
                   float(section["top_mass_kg"]), float(section["top_com_below_surface_m"]))


def centre_of_pressure(forces_n: np.ndarray, moments_nm: np.ndarray, centre_m: np.ndarray,
                       threshold_n: float) -> tuple[np.ndarray, np.ndarray]:
    """Centre of pressure of each plate in the lab frame.

    Parameters
    ----------
    forces_n, moments_nm : ndarray, shape (n, n_plates, 3)
        Ground reaction force (N) and its moment about the surface centre (N·m), lab frame.
    centre_m : ndarray, shape (n_plates, 3) or (n, n_plates, 3)
        Surface centre (m), fixed or per frame.
    threshold_n : float
        Smallest vertical force (N) for which the CoP is defined.

    Returns
    -------
    cop_m : ndarray, shape (n, n_plates, 3), NaN where not loaded.
    loaded : ndarray of bool, shape (n, n_plates), F_z ≥ threshold (False where F_z is NaN).
    """
    fz = forces_n[..., 2]
    with np.errstate(invalid="ignore"):
        loaded = fz >= threshold_n
    safe = np.where(loaded, fz, np.nan)
    offset = np.stack([-moments_nm[..., 1] / safe, moments_nm[..., 0] / safe,
                       np.zeros_like(safe)], axis=-1)
    cop = np.broadcast_to(centre_m, offset.shape) + offset
    return np.where(loaded[..., None], cop, np.nan), loaded


def to_marker_rate(signal_: np.ndarray, samples_per_frame: int, n_frames: int) -> np.ndarray:
    """The first analog sample of every marker frame: (n_frames * k, ...) -> (n_frames, ...)."""
    if signal_.shape[0] != samples_per_frame * n_frames:
        raise ValueError(f"{signal_.shape[0]} analog samples are not {samples_per_frame} per "
                         f"frame for {n_frames} frames")
    return signal_[::samples_per_frame]


def platform_acceleration(platform_m: np.ndarray, rate_hz: float) -> np.ndarray:
    """Platform acceleration (n, 3) m/s² by three-point differences of its filtered position
    (n, 3) m, twice (NaN in the first and last two frames)."""
    return central_difference(central_difference(platform_m, rate_hz), rate_hz)


def plate_shift(platform_m: np.ndarray) -> np.ndarray:
    """Displacement (n, 3) m of plates carried by the platform from where the file states them:
    the platform position (n, 3) relative to the first frame in which it is seen (zeros if it is
    never seen; NaN where it is unseen)."""
    seen = np.flatnonzero(np.isfinite(platform_m).all(axis=1))
    return platform_m - platform_m[seen[0]] if seen.size else np.zeros_like(platform_m)


def plate_series(forces_n: np.ndarray, moments_nm: np.ndarray, centre_m: np.ndarray,
                 analog_rate_hz: float, samples_per_frame: int, settings: PlateSettings,
                 platform_m: np.ndarray | None = None) -> dict[str, np.ndarray]:
    """Filtered force-plate series at the marker rate.

    Parameters
    ----------
    forces_n, moments_nm : ndarray, shape (n_frames * k, n_plates, 3)
        At the analog rate, lab frame (N, N·m about the surface centre).
    centre_m : ndarray, shape (n_plates, 3)
        Surface centres (m) as the file states them.
    analog_rate_hz : float
    samples_per_frame : int
        k, analog samples per marker frame.
    settings : PlateSettings
    platform_m : ndarray, shape (n_frames, 3), optional
        Filtered platform position (m) at the marker rate; needed when ``settings.moving``.

    Returns
    -------
    dict with ``force_n``, ``moment_nm``, ``cop_m`` (n_frames, n_plates, 3) and ``loaded``
    (n_frames, n_plates).

    Raises
    ------
    ValueError
        A cut-off not below the marker Nyquist frequency, or a moving plate without a platform.
    """
    marker_rate_hz = analog_rate_hz / samples_per_frame
    if settings.cutoff_hz >= marker_rate_hz / 2:
        raise ValueError(f"force-plate cut-off {settings.cutoff_hz:g} Hz is not below half the "
                         f"marker rate ({marker_rate_hz / 2:g} Hz): resampling would alias")
    n_frames = forces_n.shape[0] // samples_per_frame
    wrench = np.concatenate([forces_n, moments_nm], axis=-1)
    smooth, _ = lowpass(wrench, settings.cutoff_hz, analog_rate_hz, settings.filter_order)
    smooth = to_marker_rate(smooth, samples_per_frame, n_frames)
    force, moment = smooth[..., :3].copy(), smooth[..., 3:].copy()
    centre = np.broadcast_to(centre_m, force.shape).copy()
    if settings.moving:
        if platform_m is None or platform_m.shape != (n_frames, 3):
            raise ValueError("force_plates.move_with_platform needs the platform position at "
                             "every marker frame")
        inertial = settings.top_mass_kg * platform_acceleration(platform_m, marker_rate_hz)
        lever = np.array([0.0, 0.0, -settings.top_com_depth_m])
        force -= inertial[:, None, :]
        moment -= np.cross(lever, inertial)[:, None, :]
        centre += plate_shift(platform_m)[:, None, :]
    cop, loaded = centre_of_pressure(force, moment, centre, settings.cop_threshold_n)
    return {"force_n": force, "moment_nm": moment, "cop_m": cop, "loaded": loaded}
