"""A participant's subject measurements: the participant sheet, its empty cells filled from the
C3D ``PROCESSING`` group of the participant's trials (issue 18).

The sheet wins; an empty (or absent) cell takes the first value found among the participant's
trials, static and quiet trials first, then in sheet order (Vicon writes the subject's
parameters into every processed trial; a static trial's may still be 0 = not computed, e.g.
``InterAsisDistance``, and is then skipped). The QC table records each value and its source.
"""
from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import pandas as pd

from stabmargin.io.processing import PROCESSING_PARAMETERS
from stabmargin.markers import MarkerData

#: the measurements filled from the C3D file (mass, height, Plug-in Gait's inputs), sheet names
MEASUREMENTS = tuple(PROCESSING_PARAMETERS)
SHEET = "participant sheet"


def subject_measurements(participant: pd.Series, trials: pd.DataFrame,
                         data: Mapping[str, MarkerData]) -> tuple[dict[str, float], dict]:
    """The participant's measurements and their sources.

    Parameters
    ----------
    participant : the participant's sheet row (numbers as floats, NaN where empty).
    trials : the participant's included trials (``trial``, ``condition``), sheet order.
    data : trial -> the trial's ``MarkerData`` (``meta["processing"]``: ``io.c3d.read_c3d``).

    Returns
    -------
    values : measurement -> value (SI), only those found.
    qc : ``<measurement>`` -> value and ``<measurement>_source`` -> ``participant sheet`` or
        ``C3D PROCESSING (trial '<trial>')``, for each measurement found, and for mass and
        height always (NaN and ``none`` where neither gives them).
    """
    order = sorted(range(len(trials)), key=lambda i: trials.iloc[i]["condition"]
                   not in ("static", "quiet"))
    names = [trials.iloc[i]["trial"] for i in order]
    values, qc = {}, {}
    for key in MEASUREMENTS:
        sheet = participant.get(key, np.nan)
        value, source = np.nan, "none"
        if sheet is not None and not pd.isna(sheet) and float(sheet) > 0:
            value, source = float(sheet), SHEET
        else:
            for trial in names:
                found = data[trial].meta.get("processing", {}).get(key) if trial in data else None
                if found is not None:
                    value, source = float(found), f"C3D PROCESSING (trial '{trial}')"
                    break
        if np.isfinite(value):
            values[key] = value
        if np.isfinite(value) or key in ("mass_kg", "height_m"):
            qc[key], qc[f"{key}_source"] = value, source
    return values, qc
