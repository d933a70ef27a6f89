"""Trial outcomes that would be silently wrong. A landmark gap too long to fill, inside the
analysis window, must not give a MoS_peak
(issue 16: LASI missing for frames 105-160 of a small forward trial gave +0.063 m instead of
-0.0014 m, unflagged): the outcomes of every model using the landmark are NaN, with the count of
frames. A sheet direction opposite to the platform's measured motion is an error."""
import numpy as np
import pytest

from stabmargin.config import CHECKOUT
from stabmargin.io.c3d import read_c3d
from stabmargin.kinematics.landmarks import MarkerSet, calibrate_clusters
from stabmargin.kinematics.segments import SegmentModel
from stabmargin.pipeline.trial import TrialSettings, kinematics, model_series, perturbation_outcomes


@pytest.fixture(scope="module")
def trial(cohort_dir):
    ms = MarkerSet.from_yaml(CHECKOUT / "config/markersets/thesis.yaml")
    model = SegmentModel.from_yaml(CHECKOUT / "config/segment_models/winter_variants.yaml")
    calibration = calibrate_clusters(ms, read_c3d(next(cohort_dir.glob("P01/*static*.c3d"))))
    return read_c3d(next(cohort_dir.glob("P01/P01_fwd_small_1.c3d"))), ms, model, calibration


def _outcomes(data, ms, model, calibration):
    settings = TrialSettings()
    kin = kinematics(data, ms, settings, calibration)
    series = model_series(kin, model, settings, troch_height_m=0.9)
    rows, events = perturbation_outcomes(kin, series, settings, "forward", model.reference)
    return {(r["model"], r["mos_peak_definition"]): r for r in rows}, events


def test_an_unfilled_gap_in_the_window_makes_the_outcomes_nan(trial):
    data, ms, model, calibration = trial
    clean, events = _outcomes(data, ms, model, calibration)
    assert all(np.isfinite(r["mos_peak_m"]) and r["window_gap_frames"] == 0
               for r in clean.values())
    onset = events["onset_frame"] - data.first_frame
    gappy = data.subset(data.labels)
    gappy.points_m = gappy.points_m.copy()
    gappy.points_m[onset + 5:onset + 61, gappy.index("LASI")] = np.nan  # 0.56 s > max_gap_s
    rows, _ = _outcomes(gappy, ms, model, calibration)
    for key, r in rows.items():  # every variant has a pelvis, which needs LASI
        assert np.isnan(r["mos_peak_m"]) and r["mos_peak_frame"] is None, key
        assert r["window_gap_frames"] >= 56, key
        assert np.isnan(r["rms_m"]) and np.isnan(r["r"]), key


def test_a_direction_opposite_to_the_platform_motion_is_an_error(trial):
    """The sheet says backward, the platform moved forward: the MoS would be computed on the
    wrong side of the BoS."""
    data, ms, model, calibration = trial
    settings = TrialSettings()
    kin = kinematics(data, ms, settings, calibration)
    series = model_series(kin, model, settings, troch_height_m=0.9)
    with pytest.raises(ValueError, match=r"P01_fwd_small_1.c3d: the trial sheet says 'backward' "
                                         r"but the platform moved the other way \(peak velocity "
                                         r"\+[0-9.]+ m/s along ap"):
        perturbation_outcomes(kin, series, settings, "backward", model.reference)
