"""A lab without platform markers (issue 18): the CoM velocity of the xCoM in the lab frame
(``stability.velocity_frame: lab``), the onset from the trial sheet, and the floor of foot
contact measured from the feet in the participant's static trial — never an assumed z = 0, so
moving the lab's origin up changes nothing."""
import shutil

import numpy as np
import pandas as pd
import pytest

from helpers.vendor import vendor_copy
from stabmargin.io.sheets import participant_sheets
from stabmargin.pipeline.participant import process_participant


def _copy(small_cohort, dest, shift_z_m=0.0, platform=True, blank_troch=True):
    shutil.copytree(small_cohort["dir"], dest)
    for path in dest.glob("P01/*.c3d"):
        vendor_copy(path, path, shift_z_m=shift_z_m,
                    drop=(lambda lab: False) if platform else (lambda lab: lab.startswith("PLT")))
    if blank_troch:  # measured from the trochanter landmarks above the floor
        people = pd.read_csv(dest / "participants.tsv", sep="\t", dtype=str)
        people["trochanteric_height_m"] = ""
        people.to_csv(dest / "participants.tsv", sep="\t", index=False)
    cfg = dict(small_cohort["config"])
    cfg["dataset"] = dict(cfg["dataset"], participants=str(dest / "participants.tsv"),
                          trials=str(dest / "trials.tsv"), root=str(dest))
    return cfg


def _run(cfg, onsets=None, **stability):
    cfg = dict(cfg, stability=dict(cfg["stability"], **stability))
    if onsets:
        sheet = pd.read_csv(cfg["dataset"]["trials"], sep="\t", dtype=str, keep_default_na=False)
        sheet["onset_frame"] = sheet["trial"].map(lambda t: str(onsets.get(t, "")))
        sheet.to_csv(cfg["dataset"]["trials"], sep="\t", index=False)
    person, trials = participant_sheets(cfg["dataset"], "P01")
    return process_participant(cfg, person, trials)


@pytest.fixture(scope="module")
def runs(small_cohort, tmp_path_factory):
    """The participant with platform markers, and without them (lab frame, sheet onsets) at
    the original height and with every coordinate 0.5 m higher."""
    base = tmp_path_factory.mktemp("no_platform")
    tracked = _run(_copy(small_cohort, base / "tracked"))
    qc = tracked["qc"].set_index("trial")
    onsets = {t: int(f) for t, f in qc["onset_frame"].items() if np.isfinite(f)}
    lab = {name: _run(_copy(small_cohort, base / name, shift, platform=False), onsets,
                      velocity_frame="lab")
           for name, shift in (("lab", 0.0), ("raised", 0.5))}
    return {"tracked": tracked, **lab}


def test_qc_names_the_floor_the_velocity_frame_and_the_onset_source(runs):
    qc = runs["lab"]["qc"].set_index("trial")
    assert (qc["floor_source"] == "static trial 'static'").all()
    assert (qc["velocity_frame"] == "lab").all() and (qc["platform_markers_used"] == 0).all()
    pert = qc[qc["condition"] == "perturbation"]
    assert (pert["onset_source"] == "trial sheet").all() and len(pert) == 5
    assert pert["peak_platform_velocity_frame"].isna().all()  # the platform's motion is unknown
    tracked = runs["tracked"]["qc"].set_index("trial")
    assert (tracked["floor_source"] == "platform markers").all()
    assert (tracked["velocity_frame"] == "platform").all()


def test_moving_the_lab_origin_up_changes_nothing(runs):
    """Old code: the trochanteric height was measured above z = 0 without platform markers, so
    a lab whose origin is 0.5 m below the floor gave a 0.5 m longer pendulum."""
    low, high = runs["lab"]["outcomes"], runs["raised"]["outcomes"]
    assert high["trochanteric_height_m"].iloc[0] == pytest.approx(
        low["trochanteric_height_m"].iloc[0], abs=1e-6)
    cols = ["mos_ap_min_m", "mos_ml_min_m", "mos_peak_m", "mos_hull_min_m"]
    # to 1 µm: the files store millimetres as float32 (0.03 µm steps at 0.5 m)
    np.testing.assert_allclose(high[cols].to_numpy(float), low[cols].to_numpy(float), atol=1e-6)


def test_floor_from_the_static_feet_matches_the_platform(runs):
    """The static trial's lowest foot markers stand within a marker and sole (≤ 1.5 cm) of the
    platform markers' height, so contact and the trochanteric height barely move."""
    tracked = runs["tracked"]["outcomes"]["trochanteric_height_m"].iloc[0]
    lab = runs["lab"]["outcomes"]["trochanteric_height_m"].iloc[0]
    assert abs(tracked - lab) < 0.015
    qc_t = runs["tracked"]["qc"].set_index("trial")
    qc_l = runs["lab"]["qc"].set_index("trial")
    assert qc_l.loc["quiet", "frames_without_contact"] == qc_t.loc["quiet", "frames_without_contact"] == 0


def test_in_quiet_stance_on_a_still_platform_lab_and_platform_frames_agree(runs):
    """The platform does not move in quiet stance: the lab-frame xCoM equals the platform-frame
    one, so MoS_ML agrees to the effect of the trochanteric height (ω0) alone (< 1 mm)."""
    def quiet(run):
        o = run["outcomes"]
        return o[o["trial"] == "quiet"].set_index("model")["mos_ml_mean_m"]
    np.testing.assert_allclose(quiet(runs["lab"]), quiet(runs["tracked"]), atol=1e-3)


def test_stepping_without_platform_markers_is_judged_foot_against_foot(runs, small_cohort):
    """The feet ride the platform 7-26 cm: measured in the lab every trial would be a step.
    Foot against foot, each foot's displacement is the platform-relative one (to 2 mm) and the
    stepping decision the same — the simulation's truth for the small perturbations (the large
    one's counterbalance puts the lifted foot down 11 cm away, a step to the pipeline's rule)."""
    truth = pd.read_csv(small_cohort["dir"] / "truth" / "trials_truth.tsv", sep="\t")
    truth = truth.set_index("trial")["stepped"].astype(bool)
    qc = {name: runs[name]["qc"].set_index("trial") for name in ("lab", "tracked")}
    pert = {name: q[q["condition"] == "perturbation"] for name, q in qc.items()}
    assert (pert["lab"]["step_reference"] == "other foot").all()
    assert (pert["tracked"]["step_reference"] == "platform").all()
    assert pert["lab"]["stepped"].to_dict() == pert["tracked"]["stepped"].to_dict()
    np.testing.assert_allclose(pert["lab"]["max_foot_displacement_m"],
                               pert["tracked"]["max_foot_displacement_m"], atol=0.002)
    small = pert["lab"][pert["lab"]["magnitude"] == "small"]
    assert len(small) == 4
    assert small["stepped"].astype(bool).to_dict() == truth[small.index].to_dict()


def test_feet_riding_an_untracked_platform_stay_in_contact(runs):
    """Old code: the feet's lab speed (the platform's, up to 0.87 m/s) was read as their speed
    relative to the platform, so a foot standing on it lost contact and the BoS emptied."""
    qc = {name: runs[name]["qc"].set_index("trial") for name in ("lab", "tracked")}
    pert = qc["lab"]["condition"] == "perturbation"
    assert (qc["lab"].loc[pert, "contact_rule"] == "height only (moving platform untracked)").all()
    assert (qc["lab"].loc[~pert, "contact_rule"] == "height and speed").all()  # a still floor
    assert (qc["tracked"]["contact_rule"] == "height and speed").all()
    small = qc["lab"]["magnitude"] == "small"
    assert (qc["lab"].loc[small, "frames_without_contact"] == 0).all()
    assert (qc["tracked"].loc[small, "frames_without_contact"] == 0).all()
    out = runs["lab"]["outcomes"]
    peaks = out[(out["condition"] == "perturbation") & (out["mos_peak_definition"] == "xcom_extreme")]
    assert peaks["mos_peak_m"].notna().all() and (peaks["window_gap_frames"] == 0).all()
