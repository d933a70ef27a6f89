"""Gap detection, gap filling and zero-lag Butterworth low-pass filtering of marker data.

All functions work on arrays of shape (n_frames, ...) with NaN marking missing samples.
"""
from __future__ import annotations

from functools import lru_cache

import numpy as np
import pandas as pd
from scipy import interpolate, signal

def double_pass_correction(pass_order: int, n_passes: int = 2) -> float:
    """Winter's correction C = (2^(1/n_passes) − 1)^(1/(2 N)) of the cut-off of a Butterworth
    low-pass of order N per pass applied ``n_passes`` times, so that the combined gain at the
    cut-off is 1/√2 (0.802 for N = 2, n_passes = 2: the usual 4th-order zero-lag filter)."""
    return (2 ** (1 / n_passes) - 1) ** (1 / (2 * pass_order))




def find_runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """Half-open index ranges [start, stop) of the True runs of a 1-D boolean mask."""
    padded = np.concatenate([[False], np.asarray(mask, bool), [False]])
    edges = np.flatnonzero(np.diff(padded.astype(np.int8)))
    return list(zip(edges[::2].tolist(), edges[1::2].tolist()))


def gap_table(points: np.ndarray, labels: list[str], first_frame: int = 1,
              max_gap_frames: int | None = None) -> pd.DataFrame:
    """One row per gap of each marker: marker, start_frame, end_frame (inclusive), n_frames,
    and whether the gap touches the start or the end of the trial (cannot be interpolated);
    with ``max_gap_frames``, also ``filled`` (an interior gap that short is filled)."""
    n = points.shape[0]
    missing = np.isnan(points).any(axis=-1)
    runs = [(j, start, stop) for j in np.flatnonzero(missing.any(axis=0))
            for start, stop in find_runs(missing[:, j])]
    j, start, stop = (np.array(v, dtype=np.int64) for v in zip(*runs)) if runs else (
        np.zeros(0, np.int64),) * 3
    at_edge = (start == 0) | (stop == n)
    # fixed dtypes, so that a trial without gaps concatenates cleanly with the others; built
    # column-wise (a DataFrame of row dicts and astype cost more than the rest of the table)
    columns = {"marker": pd.Series(np.asarray(labels, dtype=object)[j] if runs else [],
                                   dtype="str"),
               "start_frame": first_frame + start, "end_frame": first_frame + stop - 1,
               "n_frames": stop - start, "at_edge": at_edge}
    if max_gap_frames is not None:
        columns["filled"] = ~at_edge & (stop - start <= max_gap_frames)
    return pd.DataFrame(columns)


def fill_gaps(points: np.ndarray, max_gap_frames: int) -> tuple[np.ndarray, np.ndarray]:
    """Fill interior gaps of at most ``max_gap_frames`` by a cubic spline through all valid samples.

    Parameters
    ----------
    points : ndarray, shape (n_frames, n_markers, 3)
    max_gap_frames : longest gap that is filled; longer gaps and gaps at either end stay NaN.

    Returns
    -------
    filled : ndarray, same shape
    filled_mask : ndarray of bool, shape (n_frames, n_markers), True where a value was invented.
    """
    filled = points.copy()
    n_frames, n_markers = points.shape[:2]
    filled_mask = np.zeros((n_frames, n_markers), bool)
    frames = np.arange(n_frames)
    missing = np.isnan(points).any(axis=-1)
    for j in range(n_markers):
        runs = [(a, b) for a, b in find_runs(missing[:, j])
                if a > 0 and b < n_frames and b - a <= max_gap_frames]
        valid = ~missing[:, j]
        if not runs or valid.sum() < 4:
            continue
        spline = interpolate.CubicSpline(frames[valid], points[valid, j, :], axis=0)
        for a, b in runs:
            filled[a:b, j, :] = spline(frames[a:b])
            filled_mask[a:b, j] = True
    return filled, filled_mask


@lru_cache(maxsize=32)  # a trial filters markers, platform and plates with few designs
def butterworth_coefficients(cutoff_hz: float, rate_hz: float, order: int = 4,
                             correct_double_pass: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """Coefficients of the single pass of a zero-lag Butterworth low-pass of total ``order``.

    The zero-lag filter runs a design of order ``order // 2`` forward and backward. Without the
    correction its −3 dB point of one pass is at the cut-off, so the double pass has gain 0.5
    there (Visual3D and the thesis); with Winter's correction (tan(π fc / fs) / C) the double
    pass has gain 1/√2 at the cut-off. The arrays are cached and read-only.
    """
    if order % 2:
        raise ValueError(f"zero-lag filter order must be even, got {order}")
    warped = np.tan(np.pi * cutoff_hz / rate_hz)
    if correct_double_pass:
        warped /= double_pass_correction(order // 2)
    design_hz = np.arctan(warped) * rate_hz / np.pi
    if not 0 < design_hz < rate_hz / 2:
        raise ValueError(f"cut-off {cutoff_hz:g} Hz is not below the Nyquist frequency "
                         f"{rate_hz / 2:g} Hz (half the sampling rate of {rate_hz:g} Hz)")
    b, a = signal.butter(order // 2, design_hz, btype="low", fs=rate_hz)
    b.flags.writeable = a.flags.writeable = False  # shared by every caller (cached)
    return b, a


def lowpass(data: np.ndarray, cutoff_hz: float, rate_hz: float, order: int = 4,
            correct_double_pass: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """Zero-lag Butterworth low-pass along axis 0, per contiguous run of valid samples.

    NaNs are never replaced by zeros: each column is filtered run by run. Runs too short to
    filter (shorter than the filter's padding) are set to NaN and flagged.

    Returns
    -------
    filtered : ndarray, same shape as ``data``
    too_short : ndarray of bool, shape data.shape[:2] (or (n,) for 1-D), samples dropped.
    """
    b, a = butterworth_coefficients(cutoff_hz, rate_hz, order, correct_double_pass)
    padlen = 3 * max(len(a), len(b))
    flat = data.reshape(data.shape[0], -1)
    out = np.full_like(flat, np.nan, dtype=float)
    valid = ~np.isnan(flat)
    # Columns with the same runs of valid samples (x, y, z of a marker; unbroken markers) are
    # filtered together: one filtfilt call per distinct run, not per column.
    groups: dict[bytes, list[int]] = {}
    for col in range(flat.shape[1]):
        groups.setdefault(np.packbits(valid[:, col]).tobytes(), []).append(col)
    for cols in groups.values():
        for start, stop in find_runs(valid[:, cols[0]]):
            if stop - start > padlen:
                out[start:stop, cols] = signal.filtfilt(b, a, flat[start:stop, cols], axis=0,
                                                        padlen=padlen)
    filtered = out.reshape(data.shape)
    dropped = (np.isnan(filtered) & ~np.isnan(data))
    if data.ndim == 3:
        dropped = dropped.any(axis=-1)
    return filtered, dropped


def central_difference(x: np.ndarray, rate_hz: float) -> np.ndarray:
    """Three-point central difference along axis 0, (x[i+1] − x[i−1]) · fs / 2; NaN at both ends."""
    v = np.full_like(x, np.nan, dtype=float)
    v[1:-1] = (x[2:] - x[:-2]) * (rate_hz / 2.0)
    return v
