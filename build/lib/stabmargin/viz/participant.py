"""Per-trial rerun recordings from the trial chain's kinematics (one .rrd per trial)."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from stabmargin.io.tables import write_json_atomic
from stabmargin.pipeline.participant import prepare_participant
from stabmargin.stability.margins import bos_convex_hull
from stabmargin.viz.trial import write_trial_recording
from stabmargin.pipeline.trial import model_series


def trial_recording_arguments(part, trial: str, direction: str = "") -> dict:
    """Arguments of :func:`write_trial_recording` for one processed trial.

    The MoS plotted is along the perturbation's axis; trials without one get both axes.
    """
    kin = part.kins[trial]
    model = part.setup.model
    series = model_series(kin, model, part.setup.settings, part.troch_m)
    sticks = {}
    for name, seg in model.segments.items():
        sticks[name] = (kin.resolver(seg.proximal), kin.resolver(seg.distal))
    feet = np.concatenate(list(kin.feet_m.values()), axis=1)
    platform = None
    labels = [m for m in part.setup.markerset.platform if kin.data.has(m)]
    if len(labels) == 4:
        platform = np.stack([kin.data.marker(m) for m in labels], axis=1)
    variants = [v for v in series if not v.startswith("_")]
    axes = {"forward": ["ap"], "backward": ["ap"], "left": ["ml"], "right": ["ml"]}.get(direction, ["ap", "ml"])
    mos = {(v if len(axes) == 1 else f"{v} {a.upper()}"): series[v][f"mos_{a}"]
           for v in variants for a in axes}
    return dict(rate_hz=kin.data.rate_hz, first_frame=kin.data.first_frame,
                marker_labels=kin.data.labels, markers_m=kin.data.points_m, sticks=sticks,
                coms_m={v: series[v]["com"] for v in variants},
                xcom_m={v: np.stack([series[v]["xcom_ap"], series[v]["xcom_ml"],
                                     series[v]["com"][:, 2]], axis=1) for v in variants},
                bos_outline_m=bos_convex_hull(feet), platform_m=platform,
                mos_m=mos)


def record_participant(cfg: dict, participant: pd.Series, trials: pd.DataFrame,
                       out_dir: str | Path) -> list[Path]:
    """Write ``<out_dir>/<trial>.rrd`` for every included non-static trial of a participant."""
    part = prepare_participant(cfg, participant, trials)
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    written = []
    for row in part.trials.itertuples():
        if row.condition == "static":
            continue
        args = trial_recording_arguments(part, row.trial, row.direction)
        written.append(write_trial_recording(out_dir / f"{row.trial}.rrd",
                                             recording_id=f"{part.pid}/{row.trial}", **args))
    index = [{"participant": part.pid, "trial": r.trial, "condition": r.condition,
              "direction": r.direction, "file": f"{r.trial}.rrd"}
             for r in part.trials.itertuples() if r.condition != "static"]
    write_json_atomic({"recordings": index}, out_dir / "index.json")
    return written
