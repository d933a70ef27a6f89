"""The ``forceplates`` table of a participant (trial × frame × plate) and its QC columns."""
from __future__ import annotations

import numpy as np
import pandas as pd

from stabmargin.io.forceplates import ForcePlateData
from stabmargin.kinematics.forceplates import PlateSettings, plate_series

COLUMNS = ("fx_n", "fy_n", "fz_n", "mx_nm", "my_nm", "mz_nm", "cop_x_m", "cop_y_m", "cop_z_m")


def empty_table() -> pd.DataFrame:
    """The table's columns with their dtypes and no rows (a trial without plates)."""
    return pd.DataFrame({"trial": pd.Series(dtype=str), "frame": pd.Series(dtype="int64"),
                         "plate": pd.Series(dtype="int64"),
                         **{c: pd.Series(dtype=float) for c in COLUMNS},
                         "loaded": pd.Series(dtype=bool)})


def plates_table(trial: str, plates: ForcePlateData | None, first_frame: int, n_frames: int,
                 section: dict, platform_m: np.ndarray | None = None
                 ) -> tuple[pd.DataFrame, dict]:
    """One trial's rows (frame × plate, plate numbered from 1) and its QC columns:
    ``force_plates`` (plates in the file), ``force_plate_loaded_frames`` (frames in which
    at least one plate carries at least ``cop_threshold_n``) and ``force_plate_zero`` (whether
    the FORCE_PLATFORM:ZERO baseline was removed, and why not)."""
    if plates is None or plates.n_plates == 0:
        return empty_table(), {"force_plates": 0, "force_plate_loaded_frames": 0,
                               "force_plate_zero": ""}
    if plates.forces_n.shape[0] != n_frames * plates.samples_per_frame:
        raise ValueError(f"{plates.source}: the force plates cover "
                         f"{plates.forces_n.shape[0] // plates.samples_per_frame} frames, the "
                         f"markers {n_frames}")
    try:
        s = plate_series(plates.forces_n, plates.moments_nm, plates.centre_m,
                         plates.analog_rate_hz, plates.samples_per_frame,
                         PlateSettings.from_config(section), platform_m)
    except ValueError as exc:
        raise ValueError(f"{plates.source}: {exc} (force_plates settings)") from None
    n_plates = plates.n_plates
    values = np.concatenate([s["force_n"], s["moment_nm"], s["cop_m"]], axis=-1)
    values = values.reshape(-1, len(COLUMNS))
    table = pd.DataFrame({"trial": pd.Series([trial], dtype=str).repeat(len(values)).to_numpy(),
                          "frame": np.repeat(np.arange(n_frames, dtype=np.int64) + first_frame,
                                             n_plates),
                          "plate": np.tile(np.arange(1, n_plates + 1, dtype=np.int64), n_frames),
                          **{c: values[:, k] for k, c in enumerate(COLUMNS)},
                          "loaded": s["loaded"].reshape(-1)})
    return table, {"force_plates": n_plates,
                   "force_plate_loaded_frames": int(s["loaded"].any(axis=1).sum()),
                   "force_plate_zero": plates.zero_note}
