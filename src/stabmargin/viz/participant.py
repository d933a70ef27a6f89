"""Per-trial rerun recordings of one participant, drawn from what ``process`` wrote (one .rrd per
trial): the filtered markers and landmarks (``points.parquet``), each model's CoM, xCoM and
MoS (``timeseries.parquet``) and, where the trial has force plates, each plate's CoP and ground
reaction force (``forceplates.parquet``). Nothing is recomputed, so a recording shows what was
analysed."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from stabmargin.io.tables import write_json_atomic
from stabmargin.kinematics.segments import SegmentModel
from stabmargin.pipeline.points import TrialPoints
from stabmargin.stability.contact import contact_points
from stabmargin.stability.margins import bos_convex_hull
from stabmargin.viz.trial import write_trial_recording

AXES = {"forward": ["ap"], "backward": ["ap"], "left": ["ml"], "right": ["ml"]}


def contact_feet(points: TrialPoints, series: pd.DataFrame) -> np.ndarray:
    """(n, k, 3) BoS markers of the feet in contact, NaN for a foot not in contact: the BoS the
    analysis used (each ``bos_<side>`` role of the points with the time series'
    ``contact_<side>`` flags, ``series`` one model's rows in frame order)."""
    feet, contact = {}, {}
    for role in points.roles("bos_"):
        side = role[len("bos_"):]
        column = f"contact_{side}"
        if column not in series.columns:
            raise ValueError(f"the time series has no '{column}' column; run `process` again "
                             "(tables written before issue 19)")
        feet[side], contact[side] = points.stack(role), series[column].to_numpy(bool)
    return contact_points(feet, contact)


def plate_arrays(plates: pd.DataFrame | None, frames: np.ndarray) -> dict:
    """``force_plates_m`` of :func:`write_trial_recording` from one trial's rows of the
    ``forceplates`` table: ``"plate <k>"`` -> (CoP (n, 3) m, force (n, 3) N) on ``frames``."""
    if plates is None or plates.empty:
        return {}
    out = {}
    for k, rows in plates.groupby("plate", sort=True):
        rows = rows.sort_values("frame")
        if not np.array_equal(rows["frame"].to_numpy(), frames):
            raise ValueError(f"force plate {k}: the plate rows and the points cover different "
                             "frames; run `process` again")
        out[f"plate {k}"] = (rows[["cop_x_m", "cop_y_m", "cop_z_m"]].to_numpy(float),
                             rows[["fx_n", "fy_n", "fz_n"]].to_numpy(float))
    return out


def trial_recording_arguments(points: TrialPoints, series: pd.DataFrame, rate_hz: float,
                              model: SegmentModel, direction: str = "",
                              plates: pd.DataFrame | None = None) -> dict:
    """Arguments of :func:`write_trial_recording` for one processed trial.

    ``points``: the trial's points; ``series``: its rows of the time-series table (every model);
    ``model``: the segment model (its segments' ends are the sticks); ``plates``: its rows of
    the ``forceplates`` table (none: no plates drawn). The MoS plotted is along the
    perturbation's axis; trials without one get both axes.
    """
    sticks = {name: (points.resolve(seg.proximal), points.resolve(seg.distal))
              for name, seg in model.segments.items()}
    platform = points.stack("platform")
    platform = platform if platform.shape[1] == 4 else None
    by_model = {v: g.sort_values("frame") for v, g in series.groupby("model", sort=False)}
    variants = [v for v in model.variants if v in by_model]
    for v in variants:
        if not np.array_equal(by_model[v]["frame"].to_numpy(), points.frames):
            raise ValueError(f"model {v}: the time series and the points cover different frames")
    if not variants:
        raise ValueError(f"the time series has no rows of the models {', '.join(model.variants)}")
    feet = contact_feet(points, by_model[variants[0]])  # contact: one per frame, every model
    axes = AXES.get(direction, ["ap", "ml"])
    col = lambda v, c: by_model[v][c].to_numpy(float)  # noqa: E731
    return dict(rate_hz=rate_hz, first_frame=points.first_frame,
                marker_labels=points.names("marker"), markers_m=points.stack("marker"),
                sticks=sticks,
                coms_m={v: np.column_stack([col(v, f"com_{a}_m") for a in "xyz"])
                        for v in variants},
                xcom_m={v: np.column_stack([col(v, "xcom_ap_m"), col(v, "xcom_ml_m"),
                                            col(v, "com_z_m")]) for v in variants},
                bos_outline_m=bos_convex_hull(feet), platform_m=platform,
                mos_m={(v if len(axes) == 1 else f"{v} {a.upper()}"): col(v, f"mos_{a}_m")
                       for v in variants for a in axes},
                force_plates_m=plate_arrays(plates, points.frames))


def record_participant(cfg: dict, participant: pd.Series, trials: pd.DataFrame,
                       processed_dir: str | Path, out_dir: str | Path) -> list[Path]:
    """Write ``<out_dir>/<trial>.rrd`` for every included non-static trial of a participant,
    from the tables ``process`` wrote into ``processed_dir``."""
    processed_dir, out_dir = Path(processed_dir), Path(out_dir)
    pid = participant["participant"]
    tables = {}
    for name in ("points", "timeseries", "qc"):
        path = processed_dir / f"{name}.parquet"
        if not path.exists():
            raise FileNotFoundError(f"{path}: not found; run `process` for participant '{pid}' "
                                    "first (recordings draw what it wrote)")
        tables[name] = pd.read_parquet(path)
    model = SegmentModel.from_yaml(cfg["segment_model"])
    rate = dict(zip(tables["qc"]["trial"], tables["qc"]["rate_hz"]))
    todo = [r for r in trials[trials["include"]].itertuples() if r.condition != "static"]
    missing = [r.trial for r in todo if r.trial not in rate]
    if missing:
        raise ValueError(f"{processed_dir}: no processed tables for trial(s) {', '.join(missing)} "
                         f"of participant '{pid}'; run `process` again")
    series = dict(tuple(tables["timeseries"].groupby("trial", sort=False)))
    plates_path = processed_dir / "forceplates.parquet"  # absent: tables from before issue 19
    plates = (dict(tuple(pd.read_parquet(plates_path).groupby("trial", sort=False)))
              if plates_path.exists() else {})
    args = {r.trial: trial_recording_arguments(TrialPoints(tables["points"], r.trial),
                                               series[r.trial], float(rate[r.trial]), model,
                                               r.direction, plates.get(r.trial))
            for r in todo}  # every trial checked before the first file is written
    out_dir.mkdir(parents=True, exist_ok=True)
    written = [write_trial_recording(out_dir / f"{t}.rrd", recording_id=f"{pid}/{t}", **a)
               for t, a in args.items()]
    index = [{"participant": pid, "trial": r.trial, "condition": r.condition,
              "direction": r.direction, "file": f"{r.trial}.rrd"} for r in todo]
    write_json_atomic({"recordings": index}, out_dir / "index.json")
    return written
