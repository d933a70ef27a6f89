"""Labels as vendors write them (issue 18): a licensed real Plug-in Gait walk (BTKData, BSD-3)
rewritten with ezc3d the way other capture set-ups export it — a SUBJECTS:LABEL_PREFIXES prefix,
a lab's own ``SUBJECT_`` prefix, renamed markers, a label written twice, two subjects in one
file — reads as the same marker data as the original, or fails naming both channels."""
import numpy as np
import pandas as pd
import pytest
import yaml

from stabmargin.cli import main
from stabmargin.config import STAGE_SECTIONS, schema_defaults
from stabmargin.io.c3d import C3DReadError, read_c3d
from stabmargin.kinematics.landmarks import MarkerSet

WALK = "btk-pig/PiG_Motion-FlatFoot-Hole.c3d"


@pytest.fixture(scope="module")
def markerset(root):
    return MarkerSet.from_yaml(root / "config/markersets/plugin_gait.yaml")


@pytest.fixture(scope="module")
def original(data_dir, markerset):
    return read_c3d(data_dir / WALK, markers=markerset.referenced_markers())


def _rewrite(data_dir, out, relabel, subjects=None, second=None):
    """A copy of the walk with labels ``relabel(label)``; ``subjects`` adds SUBJECTS parameters
    (name -> values); ``second`` (prefix, shift mm) appends a second subject, the same markers
    shifted along x."""
    import ezc3d

    c3d = ezc3d.c3d(str(data_dir / WALK))
    labels = list(c3d["parameters"]["POINT"]["LABELS"]["value"])
    new = [relabel(lab) for lab in labels]
    if second:
        prefix, shift = second
        points = c3d["data"]["points"]
        moved = points.copy()
        moved[0] += shift
        c3d["data"]["points"] = np.concatenate([points, moved], axis=1)
        meta = c3d["data"]["meta_points"]
        for key in ("residuals", "camera_masks"):
            meta[key] = np.concatenate([meta[key], meta[key]], axis=1)
        new += [prefix + lab for lab in labels]
    c3d["parameters"]["POINT"]["LABELS"]["value"] = new
    for name, value in (subjects or {}).items():
        c3d.add_parameter("SUBJECTS", name, value)
    c3d.write(str(out))
    return out


def _same(a, b):
    assert a.labels == b.labels
    np.testing.assert_array_equal(a.points_m, b.points_m)


def test_vicon_label_prefixes_are_stripped(data_dir, tmp_path, markerset, original):
    """Old code: fails — '251112_KUO_LASI' kept, so no marker of the set is read."""
    path = _rewrite(data_dir, tmp_path / "kuo.c3d", lambda lab: "251112_KUO_" + lab,
                    {"LABEL_PREFIXES": ["251112_KUO_"], "NAMES": ["KUO"]})
    got = read_c3d(path, markers=markerset.referenced_markers())
    _same(got, original)
    assert got.meta["labels_in_file"]["LASI"] == "251112_KUO_LASI"


def test_name_colon_prefix_is_stripped(data_dir, tmp_path, markerset, original):
    """Old code: passes (it split at ':' already) — kept as the Nexus baseline."""
    path = _rewrite(data_dir, tmp_path / "nexus.c3d", lambda lab: "Subject:" + lab)
    _same(read_c3d(path, markers=markerset.referenced_markers()), original)


def test_configured_prefix_and_rename(data_dir, tmp_path, markerset, original):
    """Old code: fails — read_c3d has no ``labels`` rules (TypeError)."""
    renamed = {"LASI": "L_ASIS", "RASI": "R_ASIS"}
    path = _rewrite(data_dir, tmp_path / "lab.c3d",
                    lambda lab: "SUBJECT_" + renamed.get(lab, lab))
    rules = {"prefix": "SUBJECT_", "rename": {"L_ASIS": "LASI", "SUBJECT_R_ASIS": "RASI"}}
    _same(read_c3d(path, markers=markerset.referenced_markers(), labels=rules), original)


def test_a_label_written_twice_names_both_channels(data_dir, tmp_path, markerset):
    """Old code: fails — its message gave 0-based columns, not the channels' labels."""
    path = _rewrite(data_dir, tmp_path / "twice.c3d", lambda lab: "LASI" if lab == "RASI" else lab)
    with pytest.raises(C3DReadError, match=r"'LASI' from channel 20 'LASI' and channel 21 'LASI'"):
        read_c3d(path, markers=markerset.referenced_markers())


def test_prefix_and_plain_label_that_meet_name_both_channels(data_dir, tmp_path, markerset):
    """``Subject:LASI`` and ``LASI`` in one file become one name. Old code: fails (message)."""
    path = _rewrite(data_dir, tmp_path / "meet.c3d",
                    lambda lab: "Subject:LASI" if lab == "RASI" else lab)
    with pytest.raises(C3DReadError, match=r"channel 20 'LASI' and channel 21 'Subject:LASI'"):
        read_c3d(path, markers=markerset.referenced_markers())


def test_two_subjects_in_one_file(data_dir, tmp_path, markerset, original):
    """Without labels.subject: an error naming both channels and the subjects; with it, that
    subject's markers only. Old code: fails (message; no ``labels`` argument)."""
    path = _rewrite(data_dir, tmp_path / "two.c3d", lambda lab: "ANTO_M:" + lab,
                    {"NAMES": ["ANTO_M", "OTHER"], "LABEL_PREFIXES": ["ANTO_M:", "OTHER:"]},
                    second=("OTHER:", 1000.0))
    wanted = markerset.referenced_markers()
    with pytest.raises(C3DReadError) as err:
        read_c3d(path, markers=wanted)
    assert "'LASI' from channel 20 'ANTO_M:LASI' and channel 213 'OTHER:LASI'" in str(err.value)
    assert "labels.subject" in str(err.value)
    _same(read_c3d(path, markers=wanted, labels={"subject": "ANTO_M"}), original)
    other = read_c3d(path, markers=wanted, labels={"subject": "OTHER:"})  # by prefix
    # the shift is stored in the file's float32: equal to 1 µm
    np.testing.assert_allclose(other.points_m, original.points_m + [1.0, 0.0, 0.0], atol=1e-6)
    with pytest.raises(C3DReadError, match="labels.subject 'NOBODY' is not in the file"):
        read_c3d(path, markers=wanted, labels={"subject": "NOBODY"})


def test_labels_section_has_its_defaults_and_reaches_process():
    """Old code: fails — no ``labels`` section, and process could not read one."""
    assert schema_defaults("labels") == {"prefix": "", "rename": {}, "subject": None}
    assert "labels" in STAGE_SECTIONS["process"]


def test_inspect_lists_events_plates_and_unresolved_landmarks(data_dir, tmp_path, root, capsys):
    """Old code: fails — inspect had no --markerset, nor events, subjects or plates."""
    path = _rewrite(data_dir, tmp_path / "kuo.c3d",
                    lambda lab: "251112_KUO_" + ("LASIS" if lab == "LASI" else lab),
                    {"LABEL_PREFIXES": ["251112_KUO_"], "NAMES": ["KUO"]})
    assert main(["inspect", str(path), "--markerset",
                 str(root / "config/markersets/plugin_gait.yaml")]) == 0
    out = capsys.readouterr().out
    for text in ("320 (143-462) at 100 Hz", "subjects KUO; label prefixes '251112_KUO_'",
                 "LFHD <- 251112_KUO_LFHD", "events   10", "1.470 s  frame 148  Foot Strike (Right)",
                 "force plates 2 (type 2, 2)", "analog channels 38 at 1000 Hz",
                 "25 of 39 landmarks resolve",  # 17 of the Winter models + 22 Plug-in Gait
                 "MISSING pig_knee_left: lacks LASI",
                 "MISSING hip_left: lacks LASI (LASI: closest LASIS"):
        assert text in out, out


def test_validate_lists_every_missing_landmark_of_every_trial(data_dir, tmp_path, root, capsys):
    """Old code: fails — validate read the sheets only and said ok."""
    good = _rewrite(data_dir, tmp_path / "good.c3d", lambda lab: "Subject:" + lab)
    no_knees = _rewrite(data_dir, tmp_path / "knees.c3d",
                        lambda lab: {"LKNE": "LKNEE", "RKNE": "RKNEE"}.get(lab, lab))
    no_pelvis = _rewrite(data_dir, tmp_path / "pelvis.c3d", lambda lab: "X" if lab == "LPSI" else lab)
    pd.DataFrame({"participant": ["P1"], "sex": ["F"], "age_y": ["30"], "height_m": ["1.7"],
                  "mass_kg": ["60"]}).to_csv(tmp_path / "people.tsv", sep="\t", index=False)
    pd.DataFrame({"participant": ["P1"] * 3, "trial": ["a", "b", "c"],
                  "file": [good.name, no_knees.name, no_pelvis.name],
                  "condition": ["gait"] * 3, "direction": [""] * 3, "magnitude": [""] * 3,
                  "include": ["true"] * 3, "reason": [""] * 3}
                 ).to_csv(tmp_path / "trials.tsv", sep="\t", index=False)
    cfg = {"dataset": {"simulated": False, "root": str(tmp_path),
                       "participants": str(tmp_path / "people.tsv"),
                       "trials": str(tmp_path / "trials.tsv")},
           "markerset": str(root / "config/markersets/plugin_gait.yaml"),
           "stability": {"velocity_frame": "lab"}}  # Plug-in Gait has no platform markers
    (tmp_path / "cfg.yaml").write_text(yaml.safe_dump(cfg))
    assert main(["validate", "--config", str(tmp_path / "cfg.yaml")]) == 1
    err = capsys.readouterr().err
    for text in ("P1/b", "landmark 'knee_left' lacks LKNE", "landmark 'knee_right' lacks RKNE",
                 "P1/c", "landmark 'pelvis_centre' lacks LPSI", "landmark 'hip_left' lacks LPSI"):
        assert text in err, err
    assert "P1/a" not in err


def test_summary_reads_flat_event_times_without_the_samples(root):
    """EVENT:TIMES as flat (minutes, seconds) pairs (BTKData's Full walk); the header-only read
    gives the header's frames. Old code: fails — no io.c3d_header."""
    from stabmargin.io.c3d_header import read_c3d_summary

    s = read_c3d_summary(root / "data/real/btk-pig/PiG_Motion-FlatFoot-Full.c3d")
    assert (s.n_frames, s.first_frame, s.rate_hz, s.subjects) == (315, 148, 100.0, ["BELT_C"])
    assert len(s.events) == 12 and (s.events[0].label, s.events[0].context) == ("Foot Strike", "Right")
    assert s.events[0].time_s == pytest.approx(1.53, abs=1e-6)
    # time 0 is frame 1: every event of the cropped trial (frames 148-462) falls inside it
    assert s.events[0].frame == 154 and s.events[-1].frame == 460
