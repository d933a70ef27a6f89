"""Issue 19: the recordings draw each force plate's CoP and ground reaction force."""
import numpy as np
import pandas as pd
import pytest
import rerun as rr

from stabmargin.config import load_config
from stabmargin.io.sheets import participant_sheets
from stabmargin.pipeline.participant import process_participant, write_tables
from stabmargin.viz.participant import record_participant
from stabmargin.viz.rerun_common import verify_rrd
from stabmargin.viz.trial import GRF_M_PER_N, write_trial_recording

from tests.unit.test_recording import FIRST, N, blueprint_views, read_rows, trial_kwargs

PLATE = rr.escape_entity_path_part("plate 1")


def _plate():
    """A CoP moving along x and a 700 N force leaning forward; unloaded in frames 30-39."""
    t = np.arange(N) / 100.0
    cop = np.c_[0.2 + 0.1 * t, 0.1 + 0 * t, 0 * t]
    force = np.c_[50 + 0 * t, -10 + 0 * t, 700 + 0 * t]
    cop[30:40] = np.nan
    return cop, force


def test_cop_and_grf_arrow_per_plate_scaled_one_metre_per_1000_newtons(tmp_path):
    cop, force = _plate()
    path = write_trial_recording(tmp_path / "t.rrd", **trial_kwargs(),
                                 force_plates_m={"plate 1": (cop, force)})
    verify_rrd(path)
    rows = read_rows(path)
    arrows = rows[f"/world/forceplates/{PLATE}/grf"]
    points = rows[f"/world/forceplates/{PLATE}/cop"]
    assert arrows["frame"] == list(range(FIRST, FIRST + N))  # a row per frame, empty unloaded
    for i in (0, 29, 40, N - 1):
        np.testing.assert_allclose(arrows["Arrows3D:vectors"][i][0], force[i] * 1e-3, atol=1e-6)
        np.testing.assert_allclose(arrows["Arrows3D:origins"][i][0], cop[i], atol=1e-6)
        np.testing.assert_allclose(points["Points3D:positions"][i][0], cop[i], atol=1e-6)
    assert all(arrows["Arrows3D:vectors"][i] == [] for i in range(30, 40))
    assert all(points["Points3D:positions"][i] == [] for i in range(30, 40))
    np.testing.assert_allclose([v[0] for v in rows[f"/grf/{PLATE}"]["Scalars:scalars"]], 700.0)
    assert ("TimeSeries", "grf") in blueprint_views(path)
    assert GRF_M_PER_N == 1e-3


def test_no_plates_no_plate_entities(tmp_path):
    path = write_trial_recording(tmp_path / "t.rrd", **trial_kwargs())
    assert not any("forceplates" in e or e.startswith("/grf") for e in read_rows(path))
    assert ("TimeSeries", "grf") not in blueprint_views(path)


def test_a_plate_of_the_wrong_length_raises_before_writing(tmp_path):
    cop, force = _plate()
    with pytest.raises(ValueError, match="force_plates_m"):
        write_trial_recording(tmp_path / "t.rrd", **trial_kwargs(),
                              force_plates_m={"plate 1": (cop[:-1], force[:-1])})
    assert list(tmp_path.iterdir()) == []


def test_the_real_walk_recording_draws_what_forceplates_parquet_holds(root, tmp_path, monkeypatch):
    monkeypatch.chdir(root)  # the configuration's paths are relative to the checkout
    cfg = load_config(root / "config/config.plugin_gait.yaml")
    person, trials = participant_sheets(cfg["dataset"], "BTK01")
    tables = process_participant(cfg, person, trials)
    names = ("timeseries", "points", "qc", "forceplates")
    write_tables({k: tables[k] for k in names}, {k: tmp_path / f"{k}.parquet" for k in names})
    (path,) = record_participant(cfg, person, trials, tmp_path, tmp_path / "rec")
    verify_rrd(path)
    rows = read_rows(path)
    plates = pd.read_parquet(tmp_path / "forceplates.parquet")
    for k in (1, 2):
        mine = plates[plates["plate"] == k].sort_values("frame")
        arrows = rows[f"/world/forceplates/{rr.escape_entity_path_part(f'plate {k}')}/grf"]
        drawn = {f: v[0] for f, v in zip(arrows["frame"], arrows["Arrows3D:vectors"]) if v}
        loaded = mine[mine["loaded"]]
        assert len(drawn) == len(loaded) > 10                 # drawn exactly where loaded
        for row in loaded.iloc[::10].itertuples():
            np.testing.assert_allclose(drawn[row.frame], np.array([row.fx_n, row.fy_n, row.fz_n])
                                       * GRF_M_PER_N, rtol=1e-6)
