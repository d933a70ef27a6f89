"""The bodies of the subject-specific FSR: per participant the quantities that scale the six-body
model (``fsr.subjects``), from the participant sheet and the processed trials."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from stabmargin.study2.analysis import normalised_com


def stance_bos_width_m(ts: pd.DataFrame, onset_frame: int, baseline_s: float) -> float:
    """ℓ_B (m) of the stance a trial was perturbed from: the mean distance of the lateral BoS
    edges over the ``baseline_s`` before the onset (the strategy's baseline window)."""
    ts = ts.sort_values("frame")
    t = ts["time_s"].to_numpy(float)
    onset = int(np.searchsorted(ts["frame"].to_numpy(), onset_frame))
    before = (t >= t[onset] - baseline_s) & (t <= t[onset])
    _, width = normalised_com(0.0, ts["lateral_right_y_m"].to_numpy()[before],
                              ts["lateral_left_y_m"].to_numpy()[before])
    return float(np.nanmean(width))


def participant_bodies(results: Path, people: pd.DataFrame, reference_model: str,
                       baseline_s: float) -> pd.DataFrame:
    """One row per participant with a large leftward perturbation: ``height_m``, ``mass_kg``
    (as the trial chain used them: the sheet, or the C3D PROCESSING group where the sheet's cell
    is empty), ``trochanteric_height_m`` and ``omega0_per_s`` (as the trial chain used them: QC),
    ``bos_width_m`` (the median over those trials of :func:`stance_bos_width_m`), with
    ``*_source`` columns and the number of trials."""
    qc = pd.read_parquet(results / "study1" / "qc.parquet")
    large = qc[(qc["condition"] == "perturbation") & (qc["magnitude"] == "large")
               & (qc["direction"] == "left")]
    rows = []
    for pid, trials in large.groupby("participant"):
        person = people[people["participant"] == pid]
        if person.empty:
            raise ValueError(f"participant {pid!r} of the processed trials is not in the "
                             "participant sheet")
        ts = pd.read_parquet(results / "study1" / "participants" / pid / "timeseries.parquet",
                             filters=[("model", "==", reference_model)])
        widths = [stance_bos_width_m(ts[ts["trial"] == t.trial], int(t.onset_frame), baseline_s)
                  for t in trials.itertuples()]
        body = {}
        for key in ("height_m", "mass_kg"):  # as the trial chain used them (sheet or C3D)
            column = f"subject_{key}"
            if column in trials and np.isfinite(float(trials[column].iloc[0])):
                body[key] = float(trials[column].iloc[0])
                body[f"{key.split('_')[0]}_source"] = str(trials.get(f"{column}_source",
                                                                     pd.Series(["QC"])).iloc[0])
            else:
                body[key] = float(person[key].iloc[0])
                body[f"{key.split('_')[0]}_source"] = "participant sheet"
        rows.append({"participant": pid, **body,
                     "trochanteric_height_m": float(trials["trochanteric_height_m"].iloc[0]),
                     "trochanteric_height_source": str(trials["trochanteric_height_source"].iloc[0])
                     if "trochanteric_height_source" in trials else "",
                     "bos_width_m": float(np.nanmedian(widths)),
                     "bos_width_source": f"median of {len(widths)} large leftward trials, "
                                         f"{baseline_s:g} s before onset",
                     "omega0_per_s": float(trials["omega0_ml_rad_s"].iloc[0]),
                     "n_trials": len(widths)})
    if not rows:
        raise ValueError("no large leftward perturbation among the processed trials: no body "
                         "for a subject-specific FSR")
    return pd.DataFrame(rows)
