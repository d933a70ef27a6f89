"""Rerun recording of ξ(t) of one large leftward trial: the trial's state (c̄, ċ/ω0 in BoS widths)
moving against the time-resolved FSR boundary at the trial's platform time, and ξ(t), the
boundary and the platform time as series (beyond the thesis' two instants).

The phase plane is drawn like the FSR recordings' (``viz.fsr``): c̄ along y, the extrapolated
velocity along z, at x = 0, viewed from the front.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from stabmargin.viz.rerun_common import (atomic_recording, checked_shape, front_eye,
                                         frontal_points, model_color, send_points, send_scalars,
                                         send_strips, split_on_nan, time_columns)

APPLICATION_ID = "stabmargin_xi"


def _blueprint(points: np.ndarray) -> rrb.Blueprint:
    eye = front_eye(points)
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Spatial3DView(origin="phase", name="State vs time-resolved FSR "
                                                   "(y: c̄, z: ċ/(ω0 ℓ_B))", eye_controls=eye),
            rrb.Vertical(rrb.TimeSeriesView(origin="xi", name="ξ(t) (cm)"),
                         rrb.TimeSeriesView(origin="platform", name="Platform time (s)")),
            column_shares=[3, 2]),
        rrb.TimePanel(timeline="time_s"))


def write_xi_recording(path: str | Path, *, frames: np.ndarray, time_s: np.ndarray,
                       platform_time_s: np.ndarray, c_bar: np.ndarray,
                       velocity_bos_widths: np.ndarray, xi_cm: np.ndarray,
                       boundary_cbar: np.ndarray, boundary_bos_widths: np.ndarray,
                       label: str, recording_id: str | None = None) -> Path:
    """Write the ξ(t) recording of one trial.

    Parameters
    ----------
    path : output ``*.rrd`` (written via ``*.rrd.part``).
    frames : (n,) C3D frame numbers; time_s : (n,) s after the onset; platform_time_s : (n,) s.
    c_bar : (n,) CoM in BoS widths from the right boundary.
    velocity_bos_widths : (n,) ċ/(ω0 ℓ_B), the extrapolated velocity in BoS widths.
    xi_cm : (n,) ξ(t), cm.
    boundary_cbar : (k,) c̄ grid of the boundary.
    boundary_bos_widths : (n, k) the boundary ċ_max/(ω0 ℓ_B) at each frame's platform time (NaN
        where undefined).
    label : recording name.
    """
    n = checked_shape("time_s", time_s, None, ()).shape[0]
    for name, a in (("frames", frames), ("platform_time_s", platform_time_s), ("c_bar", c_bar),
                    ("velocity_bos_widths", velocity_bos_widths), ("xi_cm", xi_cm)):
        checked_shape(name, a, n, ())
    grid = checked_shape("boundary_cbar", boundary_cbar, None, ())
    bound = checked_shape("boundary_bos_widths", boundary_bos_widths, n, (len(grid),))
    state = frontal_points(c_bar, velocity_bos_widths)
    strips = [max(split_on_nan(frontal_points(grid, row)), key=len, default=None) for row in bound]
    index = time_columns(frames, time_s)
    blueprint = _blueprint(np.vstack([state, frontal_points(grid, np.nanmin(bound, axis=0))]))
    with atomic_recording(path, application_id=APPLICATION_ID, blueprint=blueprint,
                          recording_id=recording_id, name=label) as rec:
        rec.log("phase", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True, strict=True)
        rec.log("phase/boundary", rr.LineStrips3D.from_fields(radii=0.004, colors=(255, 80, 80)),
                static=True, strict=True)
        send_strips(rec, "phase/boundary", index, strips)
        rec.log("phase/path", rr.LineStrips3D(split_on_nan(state), radii=0.002,
                                              colors=(150, 150, 150)), static=True, strict=True)
        rec.log("phase/state", rr.Points3D.from_fields(radii=0.015, colors=model_color(0)),
                static=True, strict=True)
        send_points(rec, "phase/state", index, state)
        send_scalars(rec, "xi/xi_cm", frames, time_s, xi_cm)
        send_scalars(rec, "platform/time_s", frames, time_s, platform_time_s)
    return Path(path)


def record_xi(series, surface, l_b_model_m: float, out_dir: Path) -> list[dict]:
    """One ξ(t) recording per trial of ``series`` (``xi_series.csv`` rows of one start-state
    rule) against ``surface`` (``fsr.continuous.BoundarySurface``: m for the model's BoS width
    ``l_b_model_m``); states and boundaries in BoS widths. Returns the index rows."""
    out_dir = Path(out_dir)
    index = []
    for (pid, trial), g in series.groupby(["participant", "trial"], sort=True):
        g = g.sort_values("frame")
        tau = g["platform_time_s"].to_numpy(float)
        boundary = surface.at_instants(tau) / l_b_model_m
        name = f"{pid}_{trial}"
        write_xi_recording(out_dir / f"{name}.rrd", frames=g["frame"].to_numpy(),
                           time_s=g["time_s"].to_numpy(float), platform_time_s=tau,
                           c_bar=g["c_bar"].to_numpy(float),
                           velocity_bos_widths=(g["xcom_velocity_m"] / g["l_b_m"]).to_numpy(float),
                           xi_cm=g["xi_cm"].to_numpy(float), boundary_cbar=surface.cbar,
                           boundary_bos_widths=boundary,
                           label=f"ξ(t) {pid} {trial} ({g['strategy'].iloc[0]})",
                           recording_id=f"xi_{name}")
        index.append({"participant": pid, "trial": trial, "condition": "xi(t)",
                      "direction": str(g["strategy"].iloc[0]), "file": f"{name}.rrd"})
    return index
