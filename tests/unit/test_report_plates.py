"""Issue 19: the report's force-plate panels (only where plates exist) and MoS_hull beside the
axis margins in the study tables."""
import numpy as np
import pandas as pd

from stabmargin.pipeline.aggregate import mos_peak_summary, mos_summary
from stabmargin.report.build import _collect
from stabmargin.report.plates import plate_panels


def _plates(n=50, n_plates=2):
    frames = np.repeat(np.arange(100, 100 + n), n_plates)
    plate = np.tile(np.arange(1, n_plates + 1), n)
    fz = np.where(plate == 1, 700.0, 0.0)
    return pd.DataFrame({"trial": "walk", "frame": frames, "plate": plate, "fx_n": 0.0,
                         "fy_n": 0.0, "fz_n": fz, "mx_nm": 0.0, "my_nm": 0.0, "mz_nm": 0.0,
                         "cop_x_m": np.where(fz > 20, 0.1, np.nan), "cop_y_m": np.where(fz > 20, 0.2, np.nan),
                         "cop_z_m": np.where(fz > 20, 0.0, np.nan), "loaded": fz > 20,
                         "participant": "P1"})


def _results(tmp_path, plates):
    results = tmp_path / "results"
    part = results / "study1" / "participants" / "P1"
    part.mkdir(parents=True)
    plates.to_parquet(part / "forceplates.parquet", index=False)
    pd.DataFrame({"participant": ["P1"], "trial": ["walk"], "rate_hz": [100.0]}).to_parquet(
        results / "study1" / "qc.parquet", index=False)
    return results


def test_a_trial_with_plates_gets_a_panel_written_beside_the_report(tmp_path):
    results, out = _results(tmp_path, _plates()), tmp_path / "report"
    (item,) = plate_panels(results, out)
    assert item["title"] == "Force plates — P1, walk" and "2 plate(s)" in item["caption"]
    assert "loaded in 50 of 50 frames" in item["caption"]
    svg = out / item["src"]
    assert svg.suffix == ".svg" and svg.is_file()
    text = svg.read_text()
    assert "vertical GRF (N)" in text and "CoP x (m)" in text and "plate 2" in text
    assert _collect(results, out)["plates"][0].src == item["src"]


def test_a_run_without_plates_gets_no_panel_and_no_section(tmp_path):
    results, out = _results(tmp_path, _plates().iloc[:0]), tmp_path / "report"
    assert plate_panels(results, out) == [] and _collect(results, out)["plates"] == []
    assert not (out / "assets").exists() or not list((out / "assets").glob("forceplates_*"))


def _outcomes():
    rows = []
    for trial, hull in (("t1", 0.02), ("t2", 0.04)):
        for definition in ("xcom_extreme", "peak_platform_velocity"):
            rows.append({"participant": "P1", "trial": trial, "condition": "perturbation",
                         "direction": "forward", "magnitude": "small", "model": "WFM",
                         "mos_peak_definition": definition, "mos_peak_m": 0.05,
                         "mos_hull_at_peak_m": hull, "mos_ap_min_m": 0.03,
                         "mos_ml_min_m": 0.08, "mos_hull_min_m": hull - 0.01})
    rows.append({"participant": "P1", "trial": "walk", "condition": "gait", "direction": None,
                 "magnitude": None, "model": "WFM", "mos_ap_min_m": -0.6, "mos_ml_min_m": -0.1,
                 "mos_hull_min_m": -0.65})
    return pd.DataFrame(rows)


def test_the_hull_margin_stands_beside_the_axis_margins():
    peak = mos_peak_summary(_outcomes())
    assert len(peak) == 2 and np.allclose(peak["mos_hull_at_peak_mean_m"], 0.03)
    assert np.allclose(peak["mos_peak_mean_m"], 0.05)
    whole = mos_summary(_outcomes()).set_index("condition")
    # one row per trial and model, whatever the number of MoS_peak definitions
    assert whole.loc["perturbation", "n_trials"] == 2
    assert np.isclose(whole.loc["perturbation", "mos_hull_min_mean_m"], 0.02)
    assert np.isclose(whole.loc["gait", "mos_hull_min_mean_m"], -0.65)   # gait kept
    assert np.isclose(whole.loc["gait", "mos_ap_min_mean_m"], -0.6)
