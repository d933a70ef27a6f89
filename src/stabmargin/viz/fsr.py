"""Rerun recording of one feasible-stability-region (FSR) solution of the 2D six-body model.

The model lives in the frontal plane (lab y left, z up); it is drawn in 3D at
x = 0 and viewed from the front (camera on +x), so the subject's left is on the
right of the screen. The phase plane (position, velocity) is drawn the same way,
position along y and velocity along z, against the FSR boundary.
"""
from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from stabmargin.viz.rerun_common import (atomic_recording, checked_shape, entity_part,
                                         front_eye, frontal_points, model_color, send_points,
                                         send_scalars, send_segment, split_on_nan, time_columns)

APPLICATION_ID = "stabmargin_fsr"

#: Links drawn between the named points of the six-body model (platform, two legs,
#: pelvis, left foot, trunk; the trunk is drawn as a triangle on the hips).
SIX_BODY_LINKS: tuple[tuple[str, str], ...] = (
    ("platform", "right_ankle"), ("right_ankle", "right_hip"), ("right_hip", "left_hip"),
    ("left_hip", "left_ankle"), ("left_ankle", "left_foot_sole"),
    ("right_hip", "trunk_top"), ("left_hip", "trunk_top"))


def _blueprint(model_pts: np.ndarray, phase_pts: np.ndarray) -> rrb.Blueprint:
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Vertical(
                rrb.Spatial3DView(origin="model", name="Six-body model (frontal plane, m)",
                                  eye_controls=front_eye(model_pts)),
                rrb.Spatial3DView(origin="phase/plane", name="Phase plane vs FSR (y: position, z: velocity)",
                                  eye_controls=front_eye(phase_pts))),
            rrb.Vertical(
                rrb.TimeSeriesView(origin="torques", name="Joint torques (N·m)"),
                rrb.TimeSeriesView(origin="phase/series", name="Phase coordinates")),
            column_shares=[3, 2]),
        rrb.TimePanel(timeline="time_s"),
    )


def _static(rec, entity: str, archetype) -> None:
    rec.log(entity, archetype, static=True, strict=True)


def _log_model(rec, index, points: Mapping[str, np.ndarray], links, com, cop) -> None:
    rec.log("model", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True, strict=True)
    for name, p in points.items():
        ent = f"model/points/{entity_part(name)}"
        _static(rec, ent, rr.Points3D.from_fields(labels=[name], radii=0.01, show_labels=False))
        send_points(rec, ent, index, p)
    for a, b in links:
        ent = f"model/links/{entity_part(a)}-{entity_part(b)}"
        _static(rec, ent, rr.LineStrips3D.from_fields(radii=0.008, colors=(250, 250, 120)))
        send_segment(rec, ent, index, points[a], points[b])
    _static(rec, "model/com", rr.Points3D.from_fields(labels=["CoM"], radii=0.025,
                                                      colors=model_color(0)))
    send_points(rec, "model/com", index, com)
    _static(rec, "model/cop", rr.Points3D.from_fields(labels=["CoP"], radii=0.02,
                                                      colors=model_color(2)))
    send_points(rec, "model/cop", index, cop)


def _log_phase(rec, index, time_s, path: np.ndarray, boundary: np.ndarray) -> None:
    rec.log("phase/plane", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True, strict=True)
    # The boundary may come as several branches separated by NaN rows.
    _static(rec, "phase/plane/fsr_boundary", rr.LineStrips3D(
        split_on_nan(boundary), radii=0.004, colors=(255, 80, 80), labels="FSR boundary"))
    _static(rec, "phase/plane/path", rr.LineStrips3D(
        split_on_nan(path), radii=0.002, colors=(150, 150, 150)))
    _static(rec, "phase/plane/state", rr.Points3D.from_fields(radii=0.012, colors=model_color(0)))
    send_points(rec, "phase/plane/state", index, path)
    send_scalars(rec, "phase/series/position", None, time_s, path[:, 1])
    send_scalars(rec, "phase/series/velocity", None, time_s, path[:, 2])


def write_fsr_recording(path: str | Path, *, time_s: np.ndarray,
                        body_points_m: Mapping[str, np.ndarray], com_m: np.ndarray,
                        cop_m: np.ndarray, joint_torques_nm: Mapping[str, np.ndarray],
                        phase_path: tuple[np.ndarray, np.ndarray],
                        fsr_boundary: tuple[np.ndarray, np.ndarray], label: str,
                        links: Sequence[tuple[str, str]] = SIX_BODY_LINKS,
                        recording_id: str | None = None) -> Path:
    """Write a .rrd recording of an FSR solution: animated model, torques, phase plane.

    Time-varying data are sent column-wise on the timeline ``time_s``.

    Parameters
    ----------
    path : str or Path
        Output file, ``*.rrd``; written via ``*.rrd.part`` and renamed when complete.
    time_s : ndarray, shape (n,)
        Solution time, seconds.
    body_points_m : dict of str -> ndarray, shape (n, 2)
        Frontal-plane positions (y, z), metres, of the model's points, e.g. platform,
        right_ankle, right_hip, left_hip, left_ankle, left_foot_sole, trunk_top.
    com_m : ndarray, shape (n, 2)
        Whole-body CoM (y, z), metres.
    cop_m : ndarray, shape (n,) or (n, 2)
        Centre of pressure, y (drawn at z = 0) or (y, z), metres.
    joint_torques_nm : dict of str -> ndarray, shape (n,)
        Joint torques, N·m, plotted as ``torques/<name>``.
    phase_path : (ndarray (n,), ndarray (n,))
        The solution in the phase plane: position (c̄ or CoM y, m) and velocity
        (m/s); drawn whole (static) with the current state as a moving point.
    fsr_boundary : (ndarray (m,), ndarray (m,))
        FSR boundary in the same axes; NaN rows split it into separate branches.
    label : str
        Recording name shown in the viewer (e.g. subject, condition, model).
    links : sequence of (str, str)
        Pairs of ``body_points_m`` names joined by a line; default
        :data:`SIX_BODY_LINKS`.
    recording_id : str, optional
        Rerun recording id; random if None.

    Returns the path of the written file. A shape mismatch or a link naming an unknown point
    raises ValueError before anything is written.
    """
    time_s = checked_shape("time_s", time_s, None, ())
    n = time_s.shape[0]
    points = {k: frontal_points(*checked_shape(f"body_points_m[{k}]", v, n, (2,)).T) for k, v in body_points_m.items()}
    unknown = sorted({p for link in links for p in link} - set(points))
    if unknown:
        raise ValueError(f"links name points not in body_points_m: {unknown}")
    com = frontal_points(*checked_shape("com_m", com_m, n, (2,)).T)
    cop = np.asarray(cop_m, float)
    cop = frontal_points(checked_shape("cop_m", cop, n, ()), 0.0) if cop.ndim == 1 else frontal_points(
        *checked_shape("cop_m", cop, n, (2,)).T)
    torques = {k: checked_shape(f"joint_torques_nm[{k}]", v, n, ()) for k, v in joint_torques_nm.items()}
    path_pts = frontal_points(*(checked_shape("phase_path", a, n, ()) for a in phase_path))
    bx, bv = (np.asarray(a, float) for a in fsr_boundary)
    boundary = frontal_points(checked_shape("fsr_boundary", bx, None, ()), checked_shape("fsr_boundary", bv, len(bx), ()))

    model_pts = np.vstack([*points.values(), com]) if points else com
    blueprint = _blueprint(model_pts, np.vstack([boundary, path_pts]))
    index = time_columns(None, time_s)
    with atomic_recording(path, application_id=APPLICATION_ID, blueprint=blueprint,
                          recording_id=recording_id, name=label) as rec:
        _log_model(rec, index, points, links, com, cop)
        for name, tau in torques.items():
            _static(rec, f"torques/{entity_part(name)}", rr.SeriesLines.from_fields(names=[name]))
            send_scalars(rec, f"torques/{entity_part(name)}", None, time_s, tau)
        _log_phase(rec, index, time_s, path_pts, boundary)
    return Path(path)
