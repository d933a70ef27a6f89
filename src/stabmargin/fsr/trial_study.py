"""A study trial, processed as Study 1 processes it (gap fill, filter, landmarks), in the
six-body model's coordinates: the data side of ``fsr solve --trial-guess``."""
from __future__ import annotations

import numpy as np

from .. import stability as st
from .trial_guess import model_coordinates

LANDMARKS = ("hip_right", "hip_left", "ankle_right", "ankle_left")


def trial_coordinates(study_config: str, participant: str, trial: str,
                      duration_s: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """(t_s (n,), q (n, 5)) from the perturbation onset over ``duration_s`` of one trial.

    Raises ValueError naming the participant or trial that is not in the sheets, a landmark the
    marker set cannot resolve, or a trial without a perturbation onset.
    """
    from ..batch import prepare_participant
    from ..config import load_config
    from ..sheets import load_sheets

    cfg = load_config(study_config)
    people, trials = load_sheets(cfg["dataset"]["participants"], cfg["dataset"]["trials"],
                                 cfg["dataset"]["root"])
    row = people[people["participant"] == participant]
    if row.empty:
        raise ValueError(f"participant '{participant}' is not in {cfg['dataset']['participants']}")
    mine = trials[trials["participant"] == participant]
    if trial not in set(mine["trial"]):
        raise ValueError(f"trial '{trial}' of participant '{participant}' is not in "
                         f"{cfg['dataset']['trials']}")
    # only this trial, plus the static trial the cluster calibration needs
    part = prepare_participant(cfg, row.iloc[0],
                               mine[(mine["trial"] == trial) | (mine["condition"] == "static")])
    kin = part.kins[trial]
    lm = {}
    for name in LANDMARKS + ("ankle_medial_left",):
        try:
            lm[name] = kin.resolver(name)
        except KeyError as exc:
            raise ValueError(f"{kin.data.source}: landmark '{name}' is not available in the marker "
                             f"set '{part.setup.markerset.name}' ({exc})") from None
    axis, _ = st.DIRECTION_AXIS["left"]
    settings = part.setup.settings
    onset = st.detect_onset(kin.platform_velocity_m_s[:, axis], settings.onset_threshold_m_s,
                            settings.onset_fit_fractions)
    if onset is None:
        raise ValueError(f"{kin.data.source}: no perturbation onset (platform speed never exceeds "
                         f"{settings.onset_threshold_m_s} m/s); pick a perturbation trial")
    rate = kin.data.rate_hz
    stop = min(onset + int(round(duration_s * rate)) + 1, kin.data.n_frames)
    window = slice(onset, stop)
    q = model_coordinates(lm["hip_right"][window], lm["hip_left"][window],
                          lm["ankle_right"][window], lm["ankle_left"][window],
                          lm["ankle_medial_left"][window], kin.platform_m[window])
    if not np.isfinite(q).all():
        bad = kin.data.first_frame + onset + np.flatnonzero(~np.isfinite(q).all(axis=1))
        raise ValueError(f"{kin.data.source}: landmarks missing in frames {bad[0]}–{bad[-1]}")
    return np.arange(stop - onset) / rate, q
