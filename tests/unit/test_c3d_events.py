"""Events in the C3D EVENT group (issue 18): the perturbation onset and the end of the analysis
window read from copies of simulated trials with an EVENT group written by ezc3d, as a vendor's
exporter writes it, give the same outcomes as the same frames given in the trial sheet; an event
asked for and missing is an error naming the file and the events it holds."""
import shutil

import numpy as np
import pandas as pd
import pytest
import yaml

from helpers.vendor import vendor_copy
from stabmargin.cli import main
from stabmargin.io.c3d import read_c3d
from stabmargin.io.sheets import participant_sheets
from stabmargin.pipeline.participant import process_participant

ONSET, END = "Platform Onset", "Platform Offset"


@pytest.fixture()
def study(small_cohort, tmp_path):
    """A writable copy of the small cohort, its config, and the detected onset of every
    perturbation trial (file -> C3D frame)."""
    data = tmp_path / "data"
    shutil.copytree(small_cohort["dir"], data)
    cfg = dict(small_cohort["config"])
    cfg["dataset"] = dict(cfg["dataset"], participants=str(data / "participants.tsv"),
                          trials=str(data / "trials.tsv"), root=str(data))
    qc = _run(cfg)["qc"]
    detected = dict(zip(qc["file"].map(lambda f: f.split("/")[-1]), qc["onset_frame"]))
    return data, cfg, {k: int(v) for k, v in detected.items() if np.isfinite(v)}


def _edit_sheet(cfg, edit):
    sheet = pd.read_csv(cfg["dataset"]["trials"], sep="\t", dtype=str, keep_default_na=False)
    sheet = edit(sheet)
    sheet.to_csv(cfg["dataset"]["trials"], sep="\t", index=False)


def _run(cfg, edit=None):
    if edit:
        _edit_sheet(cfg, edit)
    person, trials = participant_sheets(cfg["dataset"], "P01")
    return process_participant(cfg, person, trials)


def _with_events(cfg, **events):
    return dict(cfg, stability=dict(cfg["stability"], events={"onset": None, "end": None,
                                                                "context": None, **events}))


def _write_events(data, detected, events):
    """Every perturbation file rewritten with ``events(onset)`` -> [(label, context, frame)]."""
    for name, onset in detected.items():
        path = next(data.rglob(name))
        vendor_copy(path, path, events=events(onset))


def _sheet_frames(detected, shift_onset, shift_end=None):
    """The sheet's onset_frame (and end_frame, unless ``shift_end`` is None: empty) of every
    perturbation trial, shifted from the detected onset."""
    def edit(sheet):
        names = sheet["file"].map(lambda f: f.split("/")[-1])
        sheet["onset_frame"] = [str(detected[n] + shift_onset) if n in detected else ""
                                for n in names]
        sheet["end_frame"] = [str(detected[n] + shift_end) if n in detected and shift_end
                              is not None else "" for n in names]
        return sheet
    return edit


def _perturbations(outcomes):
    cols = ["trial", "model", "mos_peak_definition", "mos_peak_m", "mos_peak_frame", "rms_m",
            "me_m", "r", "onset_frame", "stepped", "mos_hull_window_min_m"]
    df = outcomes[outcomes["condition"] == "perturbation"][cols]
    return df.sort_values(cols[:3]).reset_index(drop=True)


def test_events_give_the_outcomes_of_the_same_frames_in_the_sheet(study):
    data, cfg, detected = study
    assert len(detected) >= 4
    by_sheet = _run(cfg, _sheet_frames(detected, 7, 57))
    _edit_sheet(cfg, lambda sheet: sheet.drop(columns=["onset_frame", "end_frame"]))
    _write_events(data, detected, lambda o: [("Foot Strike", "Left", o - 30),
                                             (ONSET, "General", o + 7), (END, "General", o + 57)])
    by_events = _run(_with_events(cfg, onset=ONSET, end=END, context="General"))
    pd.testing.assert_frame_equal(_perturbations(by_events["outcomes"]),
                                  _perturbations(by_sheet["outcomes"]))
    qc = by_events["qc"].dropna(subset=["onset_frame"])
    assert (qc["onset_source"] == "c3d_event").all() and (qc["window_end_source"] == "c3d_event").all()
    assert (qc["window_end_frame"] - qc["onset_frame"] == 50).all()
    assert (by_sheet["qc"].dropna(subset=["onset_frame"])["onset_source"] == "trial sheet").all()


def test_the_sheet_takes_precedence_over_the_events(study):
    data, cfg, detected = study
    _write_events(data, detected, lambda o: [(ONSET, "", o + 3), (END, "", o + 40)])
    out = _run(_with_events(cfg, onset=ONSET, end=END), _sheet_frames(detected, 5))
    qc = out["qc"].dropna(subset=["onset_frame"])
    first = next(iter(detected))
    row = qc[qc["file"].str.endswith(first)].iloc[0]
    # the onset from the sheet; the sheet's end column left empty for it: the event's end
    assert row["onset_source"] == "trial sheet" and row["onset_frame"] == detected[first] + 5
    assert row["window_end_source"] == "c3d_event" and row["window_end_frame"] == detected[first] + 40


def _cli_error(cfg, tmp_path, capsys):
    path, out = tmp_path / "cfg.yaml", tmp_path / "out"
    path.write_text(yaml.safe_dump(cfg))
    code = main(["process", "--config", str(path), "--participant", "P01", "--out-dir", str(out)])
    err = capsys.readouterr().err.strip()
    assert code == 1 and err.count("\n") == 0, err
    assert not out.exists()  # nothing written
    return err


def test_a_named_event_missing_from_a_trial_is_an_error_listing_its_events(study, tmp_path, capsys):
    data, cfg, detected = study
    _write_events(data, detected, lambda o: [("Foot Strike", "Left", o - 30)])
    err = _cli_error(_with_events(cfg, onset=ONSET), tmp_path, capsys)
    assert ".c3d: stability.events.onset names the event 'Platform Onset' but the file has " \
           "none; its events: 'Foot Strike' (Left) at frame" in err, err


def test_an_event_of_another_context_does_not_count(study, tmp_path, capsys):
    data, cfg, detected = study
    _write_events(data, detected, lambda o: [(ONSET, "Left", o)])
    err = _cli_error(_with_events(cfg, onset=ONSET, context="General"), tmp_path, capsys)
    assert "names the event 'Platform Onset' with context 'General' but the file has none; its " \
           "events: 'Platform Onset' (Left) at frame" in err, err


def test_an_end_event_only_before_the_onset_is_an_error(study, tmp_path, capsys):
    data, cfg, detected = study
    _write_events(data, detected, lambda o: [(END, "", o - 20), (ONSET, "", o)])
    err = _cli_error(_with_events(cfg, onset=ONSET, end=END), tmp_path, capsys)
    assert "stability.events.end names the event 'Platform Offset' but the file has none after " \
           "the onset (frame" in err, err


def test_without_events_a_window_longer_than_the_trial_is_clipped_and_flagged(study):
    data, cfg, detected = study
    long = dict(cfg, stability=dict(cfg["stability"], window_s=60.0))
    qc = _run(long)["qc"].dropna(subset=["onset_frame"])
    last = qc["n_frames"]  # the simulated trials start at frame 1
    assert (qc["window_end_frame"] == last).all() and not qc["window_complete"].any()
    assert (qc["window_end_source"] == "stability.window_s").all()


def test_event_frames_of_a_real_vicon_file_match_its_kinematics(root):
    """BTKData's Plug-in Gait walk (frames 148-462): under time 0 = frame 1 every foot strike
    falls where the heel is at its lowest (within 1 cm; it swings 20 cm higher) and every foot
    off where the toe rises — an independent check of the time-to-frame rule."""
    d = read_c3d(root / "data/real/btk-pig/PiG_Motion-FlatFoot-Full.c3d",
                 markers=["LHEE", "RHEE", "LTOE", "RTOE"])
    events = d.meta["events"]
    assert len(events) == 12
    for e in events:
        i = e.frame - d.first_frame
        assert 0 <= i < d.n_frames
        side = e.context[0]
        if e.label == "Foot Strike":
            z = d.marker(f"{side}HEE")[:, 2]
            assert z[i] - np.nanmin(z) < 0.010, e
        else:
            z = d.marker(f"{side}TOE")[:, 2]
            assert np.gradient(z)[i] * d.rate_hz > 0.3, e


def test_methods_text_states_the_events_and_the_velocity_frame(root):
    from stabmargin.config import validate_config
    from stabmargin.kinematics.segments import SegmentModel
    from stabmargin.report.methods import methods_text

    model = SegmentModel.from_yaml(root / "config/segment_models/winter_variants.yaml")
    cfg = validate_config(yaml.safe_load((root / "config/config.yaml").read_text()))
    before = " ".join(methods_text(cfg, model))
    cfg["stability"].update(events={"onset": ONSET, "end": END, "context": None},
                            velocity_frame="lab")
    after = " ".join(methods_text(cfg, model))
    assert "relative to the platform velocity" in before and "EVENT group" not in before
    assert "in the lab frame (stability.velocity_frame: lab" in after
    assert "set the onset at the event 'Platform Onset' and the window's end at the first " \
           "event 'Platform Offset' after the onset" in after


def test_validate_says_where_each_onset_comes_from_and_what_is_missing(study, tmp_path, capsys):
    """Before any job: every perturbation file without the named event, and a platform frame
    without platform markers, are listed; with them, the sources are counted."""
    data, cfg, detected = study
    names = sorted(detected)
    _write_events(data, {n: detected[n] for n in names[1:]}, lambda o: [(ONSET, "", o)])
    first = next(data.rglob(names[0]))
    vendor_copy(first, first, drop=lambda lab: lab.startswith("PLT"))  # no event, no platform
    path = tmp_path / "cfg.yaml"
    path.write_text(yaml.safe_dump(_with_events(cfg, onset=ONSET)))
    assert main(["validate", "--config", str(path)]) == 1
    err = capsys.readouterr().err
    assert "problem(s)" in err and names[0] in err, err
    assert "stability.velocity_frame is 'platform' but the file has no platform marker " \
           "(PLT1, PLT2, PLT3, PLT4): set stability.velocity_frame: lab" in err
    assert "no event 'Platform Onset' (stability.events.onset); its events: none" in err
    # the onset of the first trial in the sheet, the platform frame for the others: ok
    vendor_copy(first, first, events=[(ONSET, "", detected[names[0]])])
    path.write_text(yaml.safe_dump(dict(_with_events(cfg, onset=ONSET),
                                        stability=dict(cfg["stability"], velocity_frame="lab",
                                                       events={"onset": ONSET}))))
    _edit_sheet(cfg, _sheet_frames({names[0]: detected[names[0]]}, 0))
    assert main(["validate", "--config", str(path)]) == 0
    out = capsys.readouterr().out
    assert f"perturbation onsets from: {len(names) - 1} c3d_event, 1 trial sheet" in out, out


def test_validate_flags_a_lateral_analysis_without_platform_markers(study, tmp_path, capsys):
    data, cfg, detected = study
    large = next(data.rglob("P01_left_large_1.c3d"))
    vendor_copy(large, large, drop=lambda lab: lab.startswith("PLT"))
    _edit_sheet(cfg, _sheet_frames({large.name: detected[large.name]}, 0))
    lab = dict(cfg, stability=dict(cfg["stability"], velocity_frame="lab"))
    path = tmp_path / "cfg.yaml"
    for fsr_on, code in ((True, 1), (False, 0)):
        path.write_text(yaml.safe_dump(dict(lab, fsr=dict(cfg["fsr"], enabled=fsr_on))))
        assert main(["validate", "--config", str(path)]) == code
        err = capsys.readouterr().err
        assert ("P01/left_large_1" in err and "the lateral analysis (fsr.enabled) takes P1/P2 "
                "from the platform's motion" in err) == fsr_on, err
