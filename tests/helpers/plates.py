"""Synthetic C3D files with one force plate, for the force-plate tests."""
from __future__ import annotations

import ezc3d
import numpy as np


def one_plate_c3d(channels: np.ndarray, points: np.ndarray, ptype: int, corners_mm: np.ndarray,
                  origin_mm, zero=(1, 0)) -> ezc3d.c3d:
    """An ezc3d file at 100 Hz with one marker ``M`` (``points``: (4, 1, n_frames), mm) and one
    plate of type ``ptype`` on six analog channels Fx..Mz (``channels``: (6, n_samples), N and
    N·mm, n_samples a multiple of n_frames), its ``corners_mm`` (4, 3), ``origin_mm`` (3,) and
    ZERO range. The default file's FORCE_PLATFORM parameters are floats; ezc3d's plate module
    wants USED, TYPE and CHANNEL as integers, which the writer takes from the arrays' dtype."""
    c3d = ezc3d.c3d()
    n_frames = points.shape[2]
    c3d["parameters"]["POINT"]["RATE"]["value"] = [100.0]
    c3d["parameters"]["POINT"]["LABELS"]["value"] = ["M"]
    c3d["parameters"]["POINT"]["UNITS"]["value"] = ["mm"]
    c3d["parameters"]["ANALOG"]["RATE"]["value"] = [100.0 * (channels.shape[1] // n_frames)]
    c3d["parameters"]["ANALOG"]["LABELS"]["value"] = ["Fx", "Fy", "Fz", "Mx", "My", "Mz"]
    c3d["parameters"]["ANALOG"]["UNITS"]["value"] = ["N"] * 3 + ["Nmm"] * 3
    c3d["data"]["points"] = points
    c3d["data"]["analogs"] = np.asarray(channels, float)[None]
    fp = c3d["parameters"]["FORCE_PLATFORM"]
    fp["USED"]["value"] = np.array([1])
    fp["TYPE"]["value"] = np.array([ptype])
    fp["ZERO"]["value"] = np.array(zero)
    fp["CHANNEL"]["value"] = np.arange(1, 7)[:, None]
    fp["CORNERS"]["value"] = np.asarray(corners_mm, float).T[:, :, None]
    fp["ORIGIN"]["value"] = np.asarray(origin_mm, float)[:, None]
    return c3d
