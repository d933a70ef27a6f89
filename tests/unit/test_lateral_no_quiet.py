"""Study 2 on a study without quiet-stance trials (issue 18): the lateral stage runs, and what
needs a quiet trial (its ξ rows of Table 6.3, its ANOVA) says it is not available and why."""
import json
import shutil
from pathlib import Path

import numpy as np
import pandas as pd
import yaml

from stabmargin.cli import main
from stabmargin.fsr.hof import hof_boundary
from stabmargin.io.sheets import participant_sheets
from stabmargin.pipeline.participant import process_participant, write_tables
from stabmargin.study2.run import NO_QUIET


def _fsr(tmp_path, l_b=0.3):
    """A continuous FSR and its points: Hof's boundary, S/Pmid/Ppeak 20-40 % beyond it."""
    c = np.linspace(0, 1, 101)
    hof = hof_boundary(c, l_b)
    wide = pd.DataFrame({"start_state": "free", "cbar": c, "l_B_m": l_b, "Hof": hof,
                         "S": 1.2 * hof, "Pmid": 1.3 * hof, "Ppeak": 1.4 * hof})
    wide.to_csv(tmp_path / "fsr_continuous.csv", index=False)
    points = pd.concat([pd.DataFrame({"condition": cond, "bound": "upper", "cbar": c[::25],
                                      "boundary_m": k * hof[::25], "hof_boundary_m": hof[::25],
                                      "success": True, "l_B_m": l_b, "start_state": "free"})
                        for cond, k in (("S", 1.2), ("Pmid", 1.3), ("Ppeak", 1.4))])
    points.to_csv(tmp_path / "fsr_points.csv", index=False)
    return tmp_path / "fsr_continuous.csv"


def _processed_p01(cfg: dict, tmp_path) -> Path:
    """P01 run through the trial chain into ``tmp_path/results`` as the workflow lays it out
    (timeseries, QC), with the configuration beside it as ``cfg.yaml``; the results folder."""
    person, trials = participant_sheets(cfg["dataset"], "P01")
    tables = process_participant(cfg, person, trials)
    results = tmp_path / "results"
    out = results / "study1" / "participants" / "P01"
    out.mkdir(parents=True)
    write_tables(tables, {k: out / f"{k}.parquet" for k in ("timeseries", "qc")})
    tables["qc"].to_parquet(results / "study1" / "qc.parquet")
    (tmp_path / "cfg.yaml").write_text(yaml.safe_dump({**cfg, "results_dir": str(results)}))
    return results


def test_lateral_runs_without_quiet_trials_and_says_what_is_missing(small_cohort, tmp_path):
    cfg = dict(small_cohort["config"])
    sheet = pd.read_csv(small_cohort["dir"] / "trials.tsv", sep="\t", dtype=str,
                        keep_default_na=False)
    sheet = sheet[sheet["condition"] != "quiet"]
    sheet.to_csv(tmp_path / "trials.tsv", sep="\t", index=False)
    cfg["dataset"] = dict(cfg["dataset"], trials=str(tmp_path / "trials.tsv"))
    results = _processed_p01(cfg, tmp_path)

    assert main(["lateral", "--config", str(tmp_path / "cfg.yaml"),
                 "--fsr", str(_fsr(tmp_path))]) == 0
    lateral = results / "lateral"
    mos = pd.read_csv(lateral / "mos.csv")
    assert set(mos["event"]) == {"P1", "P2"} and set(mos["trial"]) == {"left_large_1"}
    assert np.isfinite(mos["mos_cm"]).all()
    anova = pd.read_csv(lateral / "anova.csv")
    quiet = anova[anova["event"] == "quiet"]
    assert len(quiet) == 1 and quiet["note"].iloc[0] == NO_QUIET
    table = pd.read_csv(lateral / "table_6_3.csv")
    rows = table[table["event"] == "quiet"]
    assert set(rows["fsr_model"]) == {"Hof", "S"}
    assert (rows["mean_sd_cm"] == "n/a (no quiet-stance trial)").all()
    assert json.loads((lateral / "lateral_meta.json").read_text())["quiet_stance"] == NO_QUIET


def test_lateral_without_platform_markers_says_why_nothing_can_be_analysed(small_cohort, tmp_path,
                                                                         capsys):
    """P1/P2 are instants of the platform velocity: with the platform untracked they are not
    taken from a velocity of zeros (old code: P1 = P2 = the onset), the stage says why."""
    from helpers.vendor import vendor_copy

    data = tmp_path / "data"
    shutil.copytree(small_cohort["dir"], data)
    for path in data.glob("P01/*.c3d"):
        vendor_copy(path, path, drop=lambda lab: lab.startswith("PLT"))
    truth = pd.read_csv(data / "truth" / "trials_truth.tsv", sep="\t", dtype=str,
                        keep_default_na=False).set_index("trial")["onset_frame"]
    sheet = pd.read_csv(data / "trials.tsv", sep="\t", dtype=str, keep_default_na=False)
    sheet = sheet[sheet["condition"] != "quiet"].assign(onset_frame=lambda s: s["trial"].map(truth))
    sheet.to_csv(data / "trials.tsv", sep="\t", index=False)
    cfg = dict(small_cohort["config"], stability=dict(small_cohort["config"]["stability"],
                                                      velocity_frame="lab"))
    cfg["dataset"] = dict(cfg["dataset"], trials=str(data / "trials.tsv"), root=str(data),
                          participants=str(data / "participants.tsv"))
    results = _processed_p01(cfg, tmp_path)
    assert main(["lateral", "--config", str(tmp_path / "cfg.yaml"),
                 "--fsr", str(_fsr(tmp_path))]) == 1
    err = capsys.readouterr().err
    assert "the large leftward trials (P01/left_large_1) have no platform markers, and P1/P2 " \
           "are instants of the platform's motion" in err, err
    assert not (results / "lateral" / "mos.csv").exists()
