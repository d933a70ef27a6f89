"""Bad input whose message used to point at the wrong cause (issue 16): each case runs the CLI
stage a user would run, asserts the one-line message names the file and the real cause, and that
nothing was written."""
import re
import shutil

import pytest
import yaml

from stabmargin.cli import main
from stabmargin.io.c3d import read_c3d, write_c3d


@pytest.fixture
def study(small_cohort, tmp_path):
    """A writable copy of the small cohort and a config file pointing at it."""
    data = tmp_path / "data"
    shutil.copytree(small_cohort["dir"], data)
    cfg = dict(small_cohort["config"])
    cfg["dataset"] = dict(cfg["dataset"], participants=str(data / "participants.tsv"),
                          trials=str(data / "trials.tsv"), root=str(data))
    return data, cfg, tmp_path


def _write_config(cfg, tmp_path):
    path = tmp_path / "config.yaml"
    path.write_text(yaml.safe_dump(cfg))
    return str(path)


def _process(cfg, tmp_path, capsys):
    out = tmp_path / "out"
    code = main(["process", "--config", _write_config(cfg, tmp_path), "--participant", "P01",
                 "--out-dir", str(out)])
    err = capsys.readouterr().err.strip()
    assert code == 1 and err.count("\n") == 0, err   # one line, an error status
    assert not out.exists()                           # nothing written
    return err


def _trial_file(data, direction):
    import pandas as pd
    trials = pd.read_csv(data / "trials.tsv", sep="\t", dtype=str, keep_default_na=False)
    return data / trials.loc[trials["direction"] == direction, "file"].iloc[0]


def _rewrite(path, keep=None, frames=None):
    d = read_c3d(path)
    labels = [m for m in d.labels if keep is None or keep(m)]
    pts = d.points_m[:, [d.labels.index(m) for m in labels]]
    write_c3d(path, pts[:frames] if frames else pts, labels, d.rate_hz)


@pytest.mark.parametrize("content, expected", [
    (b"", r"participants\.tsv: the sheet is empty \(no header row\)"),
    (b"\xff\xfe\x00\x81garbage\x00", r"participants\.tsv: not a tab-separated text sheet"),
])
def test_an_unreadable_sheet_is_named(study, capsys, content, expected):
    data, cfg, tmp_path = study
    (data / "participants.tsv").write_bytes(content)
    code = main(["validate", "--config", _write_config(cfg, tmp_path)])
    err = capsys.readouterr().err
    assert code == 1
    assert re.search(expected, err), err


def test_a_cut_off_above_nyquist_names_file_half_the_rate_and_the_setting(study, capsys):
    data, cfg, tmp_path = study
    cfg["preprocessing"] = dict(cfg["preprocessing"], cutoff_hz=60.0)
    err = _process(cfg, tmp_path, capsys)
    assert ".c3d: cut-off 60 Hz is not below the Nyquist frequency 50 Hz (half the sampling " \
           "rate of 100 Hz)" in err


def test_a_perturbation_without_platform_markers_says_so(study, capsys):
    data, cfg, tmp_path = study
    path = _trial_file(data, "left")
    _rewrite(path, keep=lambda m: not m.startswith("PLT"))
    cfg["stability"] = dict(cfg["stability"], velocity_frame="lab")
    err = _process(cfg, tmp_path, capsys)
    assert f"{path.name}: no perturbation onset — the file has none of the marker set's " \
           "platform markers, so the platform's motion is unknown; give the onset in the trial " \
           "sheet (onset_frame, a C3D frame number) or as a C3D event named by " \
           "stability.events.onset" in err


def test_velocity_relative_to_an_untracked_platform_is_an_error_that_suggests_lab(study, capsys):
    data, cfg, tmp_path = study
    path = _trial_file(data, "left")
    _rewrite(path, keep=lambda m: not m.startswith("PLT"))
    err = _process(cfg, tmp_path, capsys)  # the default stability.velocity_frame: platform
    assert f"{path.name}: stability.velocity_frame is 'platform' but the trial has no platform " \
           "marker of marker set 'thesis' (PLT1, PLT2, PLT3, PLT4)" in err
    assert "set stability.velocity_frame: lab" in err


def test_a_trial_that_ends_before_the_platform_moves_gives_speed_and_duration(study, capsys):
    data, cfg, tmp_path = study
    path = _trial_file(data, "forward")
    _rewrite(path, frames=60)  # 0.6 s: the platform has not yet moved
    err = _process(cfg, tmp_path, capsys)
    assert f"{path.name}: no perturbation onset — along ap the platform speed peaks at" in err
    assert "in the trial's 60 frames (0.60 s; low-pass cut-off 6 Hz)" in err
