"""Acceptance of issue 18: the whole workflow, sheets to report, on a vendor-like copy of a few
simulated-cohort trials — every label behind a SUBJECTS:LABEL_PREFIXES prefix, no platform
markers, no quiet-stance trial, the onset given as a C3D event (P01) or in the trial sheet
(P02, P03), the CoM velocity in the lab frame, FSR off. Its run is its own (module fixture,
its own xdist group: tests/conftest.py), in its own folders."""
import shutil

import pandas as pd
import pytest
import yaml

from helpers.sandbox import copy_workflow
from helpers.vendor import vendor_copy

from .conftest import snakemake
from .test_report import chromium_screenshot

PARTICIPANTS = ("P01", "P02", "P03")
EVENT = "Platform Onset"


def _cohort(dest):
    from stabmargin.cohort.generate import generate, load_config

    cfg = load_config()
    cfg.update(repeats=1, burn_in_s=0.5,
               durations_s={"static": 2.0, "quiet": 1.0, "perturbation": 3.5})
    generate(dest, cfg, n_participants=len(PARTICIPANTS), log=lambda *a: None)
    return dest


def _vendor_export(raw, dest):
    """The lab's export of the cohort: prefixed labels, platform markers gone, onsets from the
    platform controller's log (the simulation's true onsets) as events or sheet frames."""
    truth = pd.read_csv(raw / "truth" / "trials_truth.tsv", sep="\t", dtype=str,
                        keep_default_na=False).set_index(["participant", "trial"])["onset_frame"]
    sheet = pd.read_csv(raw / "trials.tsv", sep="\t", dtype=str, keep_default_na=False)
    sheet = sheet[sheet["condition"] != "quiet"].copy()  # no quiet-stance trial
    onset_column = []
    for row in sheet.itertuples():
        onset = truth[(row.participant, row.trial)]
        prefix = f"251112_{row.participant}_"
        events = ([(EVENT, "General", int(onset))] if onset and row.participant == "P01" else [])
        new = f"{row.participant}/{prefix}{row.trial}.c3d"
        vendor_copy(raw / row.file, dest / new, prefix=prefix, subject=row.participant,
                    drop=lambda lab: lab.startswith("PLT"), events=events)
        sheet.loc[row.Index, "file"] = new
        onset_column.append(onset if row.participant != "P01" else "")
    sheet["onset_frame"] = onset_column
    sheet.to_csv(dest / "trials.tsv", sep="\t", index=False)
    shutil.copy(raw / "participants.tsv", dest / "participants.tsv")
    return dest


@pytest.fixture(scope="module")
def vendor_run(tmp_path_factory):
    base = tmp_path_factory.mktemp("vendor")
    export = _vendor_export(_cohort(base / "raw"), base / "export")
    workdir = copy_workflow(base / "workflow")
    config = {"dataset": {"simulated": False, "root": str(export),
                          "participants": str(export / "participants.tsv"),
                          "trials": str(export / "trials.tsv")},
              "markerset": "config/markersets/thesis.yaml",
              "stability": {"velocity_frame": "lab", "events": {"onset": EVENT}},
              "fsr": {"enabled": False},
              "results_dir": "results/vendor", "reports_dir": "reports/vendor"}
    (workdir / "config" / "config.vendor.yaml").write_text(yaml.safe_dump(config))
    snakemake(workdir, "--cores", "2", "--configfile", "config/config.vendor.yaml")
    return workdir, export


def test_the_vendor_export_runs_to_a_report_with_outcomes_and_qc(vendor_run):
    workdir, export = vendor_run
    results = workdir / "results/vendor/study1"
    qc = pd.read_parquet(results / "qc.parquet")
    outcomes = pd.read_parquet(results / "trial_outcomes.parquet")
    sheet = pd.read_csv(export / "trials.tsv", sep="\t", dtype=str, keep_default_na=False)
    perturbations = sheet[sheet["condition"] == "perturbation"]
    assert len(perturbations) == 15 and "quiet" not in set(sheet["condition"])
    # outcomes for every perturbation trial, from the onsets given
    peaks = outcomes[(outcomes["condition"] == "perturbation")
                     & (outcomes["mos_peak_definition"] == "xcom_extreme")]
    got = set(zip(peaks["participant"], peaks["trial"]))
    assert got == set(zip(perturbations["participant"], perturbations["trial"]))
    # NaN only where the simulated marker gaps left a model's MoS missing in the window
    assert (peaks["mos_peak_m"].notna() | (peaks["window_gap_frames"] > 0)).all()
    assert peaks["mos_peak_m"].notna().mean() > 0.9
    pert_qc = qc[qc["condition"] == "perturbation"].set_index(["participant", "trial"])
    sources = pert_qc["onset_source"].groupby(level="participant").agg(set).to_dict()
    assert sources == {"P01": {"c3d_event"}, "P02": {"trial sheet"}, "P03": {"trial sheet"}}
    expected = perturbations.set_index(["participant", "trial"])["onset_frame"]
    sheet_rows = pert_qc.index.get_level_values("participant") != "P01"
    assert (pert_qc.loc[sheet_rows, "onset_frame"].astype(int)
            == expected[pert_qc.index[sheet_rows]].astype(int)).all()
    assert (qc["velocity_frame"] == "lab").all() and (qc["platform_markers_used"] == 0).all()
    assert (qc["floor_source"] == "static trial 'static'").all()
    assert (pert_qc["step_reference"] == "other foot").all()
    # the QC summary the report shows says it too
    summary = pd.read_csv(results / "qc_summary.csv")
    assert {"onset_source", "velocity_frame", "floor_source"} <= set(summary.columns)
    # Table 4.2 without quiet stance says so
    table = (results / "table_4_2.csv").read_text()
    assert "n/a (no quiet-stance CoM)" in table


def test_the_vendor_report_opens_in_chromium(vendor_run, tmp_path):
    workdir, _ = vendor_run
    index = workdir / "reports/vendor/index.html"
    page = index.read_text()
    assert "stability.velocity_frame: lab" in page and "EVENT group" in page
    chromium_screenshot(index, tmp_path / "report.png")
