"""Rerun recording of one motion-capture trial: markers, sticks, CoM/xCoM, BoS, MoS."""
from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from pathlib import Path

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from stabmargin.viz.rerun_common import (atomic_recording, checked_shape, closed_polygons,
                                         entity_part, model_color, send_arrows, send_points,
                                         send_scalars, send_segment, send_strips, time_columns,
                                         valid_rows)

APPLICATION_ID = "stabmargin_trial"
MARKER_RADIUS_M = 0.007
COM_RADIUS_M = 0.02
LINE_RADIUS_M = 0.004
#: length of the drawn ground reaction force: 1 m per 1000 N (a 70-kg person's weight: 0.69 m)
GRF_M_PER_N = 1e-3
PLATE_COLOR = (255, 140, 0)


def _bos_height(bos: np.ndarray) -> np.ndarray:
    """Per-frame height (m) of the BoS polygon: mean z of its valid vertices, 0 if none."""
    z = bos[..., 2].copy()
    z[~np.isfinite(z)] = np.nan
    count = np.isfinite(z).sum(axis=1)
    return np.where(count > 0, np.nansum(z, axis=1) / np.maximum(count, 1), 0.0)


def _platform_outline(corners: np.ndarray) -> list[np.ndarray | None]:
    """Closed rectangle per frame from 4 corners in any order (sorted by angle about the centre)."""
    centre = corners.mean(axis=1, keepdims=True)
    angle = np.arctan2(corners[..., 1] - centre[..., 1], corners[..., 0] - centre[..., 0])
    ordered = np.take_along_axis(corners, np.argsort(angle, axis=1)[..., None], axis=1)
    ok = valid_rows(ordered)  # a missing corner hides the platform rather than bending it
    return [np.vstack([c, c[:1]]) if good else None for c, good in zip(ordered, ok)]


def _blueprint(models: Sequence[str], plates: bool = False) -> rrb.Blueprint:
    view3d = rrb.Spatial3DView(origin="world", name="Trial (lab frame, m)")
    plots = [rrb.TimeSeriesView(origin=f"mos/{entity_part(m)}", name=f"MoS {m} (m)") for m in models]
    if plates:
        plots.append(rrb.TimeSeriesView(origin="grf", name="Vertical GRF per plate (N)"))
    layout = rrb.Horizontal(view3d, rrb.Vertical(*plots), column_shares=[3, 2]) if plots else view3d
    return rrb.Blueprint(layout, rrb.TimePanel(timeline="time_s"))


def _log_world(rec, index, marker_labels, markers_m, sticks) -> None:
    rec.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True, strict=True)
    for j, label in enumerate(marker_labels):
        ent = f"world/markers/{entity_part(label)}"
        rec.log(ent, rr.Points3D.from_fields(labels=[label], radii=MARKER_RADIUS_M,
                                             colors=(200, 200, 200), show_labels=False),
                static=True, strict=True)
        send_points(rec, ent, index, markers_m[:, j])
    for name, (prox, dist) in sticks.items():
        ent = f"world/sticks/{entity_part(name)}"
        rec.log(ent, rr.LineStrips3D.from_fields(labels=[name], radii=LINE_RADIUS_M,
                                                 colors=(250, 250, 120), show_labels=False),
                static=True, strict=True)
        send_segment(rec, ent, index, prox, dist)


def _models(coms: Mapping, xcoms: Mapping, mos: Mapping) -> list[str]:
    """All model names, in first-seen order, which fixes each model's colour."""
    return list(dict.fromkeys([*coms, *xcoms, *mos]))


def _log_models(rec, index, frames, time_s, coms, xcoms, bos_z, mos) -> None:
    for i, model in enumerate(_models(coms, xcoms, mos)):
        color, ent = model_color(i), entity_part(model)
        if model in coms:
            rec.log(f"world/com/{ent}", rr.Points3D.from_fields(
                labels=[f"CoM {model}"], radii=COM_RADIUS_M, colors=color), static=True, strict=True)
            send_points(rec, f"world/com/{ent}", index, coms[model])
        if model in xcoms:
            # Drawn in the plane of the BoS polygon, where the MoS is measured.
            xc = np.column_stack([xcoms[model][:, :2], bos_z])
            rec.log(f"world/xcom/{ent}", rr.Points3D.from_fields(
                labels=[f"xCoM {model}"], radii=0.6 * COM_RADIUS_M, colors=color), static=True,
                strict=True)
            send_points(rec, f"world/xcom/{ent}", index, xc)
        if model in mos:
            rec.log(f"mos/{ent}", rr.SeriesLines.from_fields(colors=[color], names=[model],
                                                             widths=[2.0]), static=True, strict=True)
            send_scalars(rec, f"mos/{ent}", frames, time_s, mos[model])


def write_trial_recording(path: str | Path, *, rate_hz: float, first_frame: int,
                          marker_labels: Sequence[str], markers_m: np.ndarray,
                          sticks: Mapping[str, tuple[np.ndarray, np.ndarray]],
                          coms_m: Mapping[str, np.ndarray], xcom_m: Mapping[str, np.ndarray],
                          bos_outline_m: np.ndarray | Callable[[np.ndarray], np.ndarray],
                          platform_m: np.ndarray | None, mos_m: Mapping[str, np.ndarray],
                          recording_id: str | None = None,
                          force_plates_m: Mapping[str, tuple[np.ndarray, np.ndarray]] | None = None
                          ) -> Path:
    """Write a .rrd recording of one trial, with a 3D view and one MoS plot per model.

    Every time-varying item is sent column-wise on two timelines: ``frame`` (the
    C3D frame numbers, ``first_frame + arange(n_frames)``) and ``time_s``
    (``(frame - first_frame) / rate_hz``, so the trial starts at 0 s).
    NaN samples are not drawn (empty rows), never drawn at the origin.

    Parameters
    ----------
    path : str or Path
        Output file, ``*.rrd``; written via ``*.rrd.part`` and renamed when complete.
    rate_hz : float
        Marker sampling rate, Hz.
    first_frame : int
        C3D frame number of the first sample.
    marker_labels : sequence of str, length n_markers
        One entity ``world/markers/<label>`` per marker.
    markers_m : ndarray, shape (n_frames, n_markers, 3)
        Marker positions, metres, lab frame (z up); NaN = missing.
    sticks : dict of str -> (ndarray (n_frames, 3), ndarray (n_frames, 3))
        Segment sticks, proximal and distal ends in metres (``world/sticks/<name>``).
    coms_m : dict of str -> ndarray, shape (n_frames, 3)
        CoM of each model (WFM, NAr, HTP, CoMp, ...), metres (``world/com/<model>``).
    xcom_m : dict of str -> ndarray, shape (n_frames, 3) or (n_frames, 2)
        Extrapolated CoM per model, metres. Only x and y are used: the point is
        drawn at the height of the BoS polygon (mean z of its valid vertices, 0
        if none) so it can be compared with the BoS edge (``world/xcom/<model>``).
    bos_outline_m : ndarray, shape (n_frames, k, 3), or callable
        BoS polygon vertices per frame in drawing order (NaN rows ignored; fewer
        than 3 valid vertices draws nothing), or a function mapping ``markers_m``
        to such an array, e.g. ``lambda m: bos_convex_hull(m[:, feet])``.
    platform_m : ndarray, shape (n_frames, 4, 3), or None
        Platform corner markers, metres, any order; drawn as a closed rectangle.
    mos_m : dict of str -> ndarray, shape (n_frames,)
        Margin of stability per model, metres (``mos/<model>``); NaN samples are
        dropped, so the plotted line bridges gaps.
    recording_id : str, optional
        Rerun recording id (e.g. the trial id); random if None.
    force_plates_m : dict of str -> (ndarray (n_frames, 3), ndarray (n_frames, 3)), optional
        Per plate, its centre of pressure (m; NaN where the plate is not loaded) and the ground
        reaction force (N): the CoP is drawn as a point (``world/forceplates/<plate>/cop``),
        the force as an arrow from it, GRF_M_PER_N long per newton (1 m per 1000 N;
        ``world/forceplates/<plate>/grf``), nothing where the CoP is undefined; the vertical
        force is plotted over time (``grf/<plate>``).

    Returns
    -------
    Path
        The written file.

    Raises
    ------
    ValueError
        If an array does not have the documented shape, marker labels repeat or
        ``rate_hz`` is not positive (checked before anything is written).
    """
    labels = [str(s) for s in marker_labels]
    if len(set(labels)) != len(labels):  # two markers would silently share one entity
        raise ValueError(f"duplicate marker labels: {sorted({s for s in labels if labels.count(s) > 1})}")
    if not rate_hz > 0:
        raise ValueError(f"rate_hz must be positive, got {rate_hz}")
    markers = np.asarray(markers_m, float)
    n = markers.shape[0] if markers.ndim == 3 else -1
    markers = checked_shape("markers_m", markers, n, (len(labels), 3))
    sticks = {k: (checked_shape(f"sticks[{k}] proximal", p, n, (3,)),
                  checked_shape(f"sticks[{k}] distal", d, n, (3,))) for k, (p, d) in sticks.items()}
    coms = {k: checked_shape(f"coms_m[{k}]", v, n, (3,)) for k, v in coms_m.items()}
    xcoms = {k: checked_shape(f"xcom_m[{k}]", v, n, (-1,)) for k, v in xcom_m.items()}
    mos = {k: checked_shape(f"mos_m[{k}]", v, n, ()) for k, v in mos_m.items()}
    bos = bos_outline_m(markers) if callable(bos_outline_m) else bos_outline_m
    bos = checked_shape("bos_outline_m", bos, n, (-1, 3))
    platform = None if platform_m is None else checked_shape("platform_m", platform_m, n, (4, 3))
    plates = {k: (checked_shape(f"force_plates_m[{k}] CoP", c, n, (3,)),
                  checked_shape(f"force_plates_m[{k}] force", f, n, (3,)))
              for k, (c, f) in (force_plates_m or {}).items()}

    frames = int(first_frame) + np.arange(n, dtype=np.int64)
    time_s = (frames - int(first_frame)) / float(rate_hz)
    index = time_columns(frames, time_s)
    models = [m for m in _models(coms, xcoms, mos) if m in mos]
    with atomic_recording(path, application_id=APPLICATION_ID,
                          blueprint=_blueprint(models, bool(plates)),
                          recording_id=recording_id) as rec:
        _log_world(rec, index, labels, markers, sticks)
        rec.log("world/bos", rr.LineStrips3D.from_fields(colors=(80, 160, 255), radii=LINE_RADIUS_M),
                static=True, strict=True)
        send_strips(rec, "world/bos", index, closed_polygons(bos))
        if platform is not None:
            rec.log("world/platform", rr.LineStrips3D.from_fields(colors=(160, 160, 160),
                                                                  radii=LINE_RADIUS_M),
                    static=True, strict=True)
            send_strips(rec, "world/platform", index, _platform_outline(platform))
        _log_models(rec, index, frames, time_s, coms, xcoms, _bos_height(bos), mos)
        _log_plates(rec, index, frames, time_s, plates)
    return Path(path)


def _log_plates(rec, index, frames, time_s, plates: Mapping[str, tuple]) -> None:
    for name, (cop, force) in plates.items():
        ent = f"world/forceplates/{entity_part(name)}"
        rec.log(f"{ent}/cop", rr.Points3D.from_fields(labels=[f"CoP {name}"], radii=0.012,
                                                      colors=PLATE_COLOR, show_labels=False),
                static=True, strict=True)
        send_points(rec, f"{ent}/cop", index, cop)
        rec.log(f"{ent}/grf", rr.Arrows3D.from_fields(labels=[f"GRF {name} (1 m = 1000 N)"],
                                                      radii=0.006, colors=PLATE_COLOR,
                                                      show_labels=False),
                static=True, strict=True)
        send_arrows(rec, f"{ent}/grf", index, cop, force * GRF_M_PER_N)
        rec.log(f"grf/{entity_part(name)}", rr.SeriesLines.from_fields(
            colors=[PLATE_COLOR], names=[f"Fz {name}"], widths=[2.0]), static=True, strict=True)
        send_scalars(rec, f"grf/{entity_part(name)}", frames, time_s, force[:, 2])
