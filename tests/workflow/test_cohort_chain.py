"""The trial chain against the simulated cohort's ground truth (issues 2, 3 and 6)."""
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest

from stabmargin.pipeline.participant import process_participant
from stabmargin.config import validate_config
from stabmargin.io.sheets import load_sheets

N_PARTICIPANTS = 2


@pytest.fixture(scope="session")
def cohort(root, tmp_path_factory):
    out = tmp_path_factory.mktemp("cohort")
    subprocess.run([sys.executable, "-m", "stabmargin", "cohort", "--out", str(out),
                    "--seed", "2018", "--participants", str(N_PARTICIPANTS),
                    "--config", str(root / "config/cohort.yaml")], check=True, cwd=root)
    return out


@pytest.fixture(scope="session")
def processed(root, cohort):
    cfg = validate_config({"markerset": str(root / "config/markersets/thesis.yaml"),
                           "segment_model": str(root / "config/segment_models/winter_variants.yaml")})
    people, trials = load_sheets(cohort / "participants.tsv", cohort / "trials.tsv")
    return {p.participant: process_participant(cfg, pd.Series(p._asdict()), trials[trials.participant == p.participant])
            for p in people.itertuples()}


# Bounds of the WFM-vs-truth error (issue 21). The truth is the simulated body's own CoM
# (de Leva 1996 links, src/stabmargin/cohort/anthropometry.py), its hip joint centres off
# Harrington's prediction by a published error; the pipeline's WFM is Winter's (Dempster)
# table on Harrington's hip centres. The error is therefore the sum of
#  * the tables' difference: on the neutral skeleton Winter's CoM lies 33-37 mm above de Leva's
#    and 3-5 mm behind it (docs/cohort.md) -- Dempster's cadaver trunks are heavy and thighs
#    light (thigh 10.0 % vs de Leva's 14.2 % of body mass). It turns with the body: a 10 deg
#    lean moves 6 mm of the vertical offset into the horizontal;
#  * the hip-centre error: 7.7 mm SD per axis and side (Mantovani et al. 2016, Gait Posture
#    44:48: Harrington's 3-D error 12.3 +- 5.9 mm), weighted 0.18 in WFM (half the pelvis,
#    0.567 of each thigh): 3 SD of the common mode ~ 3 mm;
#  * the chain's own error (noise, soft tissue, gaps, filtering): ~1 mm RMS, the bound this
#    test had (5 mm) when the truth was the pipeline's own model.
# Horizontal: 5 + 6 + 3 + 1 = 15 mm; 3-D: 37 + 3 + 1 plus the rotation of the offset ~ 45 mm.
HORIZONTAL_RMS_MAX_M, RMS_3D_MAX_M = 0.015, 0.045


def test_wfm_com_error_against_the_independent_truth_is_bounded_on_every_trial(cohort, processed):
    worst, horizontal = [], []
    for pid, tables in processed.items():
        ts = tables["timeseries"]
        for trial, g in ts[ts["model"] == "WFM"].groupby("trial"):
            truth = pd.read_parquet(cohort / "truth" / f"{pid}_{trial}.parquet")
            merged = g.merge(truth, on="frame", suffixes=("", "_true"))
            est = merged[["com_x_m", "com_y_m", "com_z_m"]].to_numpy()
            true = merged[["com_x_m_true", "com_y_m_true", "com_z_m_true"]].to_numpy()
            ok = ~np.isnan(est).any(axis=1)
            assert ok.mean() > 0.9, f"{pid}/{trial}: CoM missing on {100 * (1 - ok.mean()):.0f}% of frames"
            err = est[ok] - true[ok]
            worst.append((1000 * np.sqrt(np.mean(np.sum(err ** 2, axis=1))), pid, trial))
            horizontal.append((1000 * np.sqrt(np.mean(np.sum(err[:, :2] ** 2, axis=1))), pid, trial))
    worst.sort(reverse=True)
    horizontal.sort(reverse=True)
    print(f"\nWFM CoM vs truth: 3-D RMS worst {worst[0][0]:.1f} mm ({worst[0][1]}/{worst[0][2]}), "
          f"median {np.median([w[0] for w in worst]):.1f} mm; horizontal worst "
          f"{horizontal[0][0]:.1f} mm ({horizontal[0][1]}/{horizontal[0][2]}), median "
          f"{np.median([h[0] for h in horizontal]):.1f} mm over {len(worst)} trials")
    assert horizontal[0][0] < 1000 * HORIZONTAL_RMS_MAX_M
    assert worst[0][0] < 1000 * RMS_3D_MAX_M
    assert worst[-1][0] > 5.0          # the truth really is independent of the pipeline's model


def test_detected_onset_within_two_frames_of_the_truth(cohort, processed):
    truth = pd.read_csv(cohort / "truth" / "trials_truth.tsv", sep="\t", dtype={"participant": str})
    errors = []
    for pid, tables in processed.items():
        qc = tables["qc"][tables["qc"]["condition"] == "perturbation"]
        merged = qc.merge(truth, on=["participant", "trial"], suffixes=("", "_true"))
        assert len(merged) == len(qc) > 0
        errors += list(merged["onset_frame"] - merged["onset_frame_true"])
    print(f"\nonset error (frames): {pd.Series(errors).value_counts().sort_index().to_dict()}")
    assert max(abs(e) for e in errors) <= 2


def test_strategy_from_kinematics_agrees_with_the_truth(cohort, processed):
    from stabmargin.study2.analysis import trial_strategy

    truth = pd.read_csv(cohort / "truth" / "trials_truth.tsv", sep="\t", dtype={"participant": str})
    truth = truth.set_index(["participant", "trial"])["strategy"].str.lower()
    decisions = []
    for pid, tables in processed.items():
        ts, qc = tables["timeseries"], tables["qc"]
        large = qc[(qc["magnitude"] == "large") & (qc["direction"] == "left")]
        for t in large.itertuples():
            g = ts[(ts["trial"] == t.trial) & (ts["model"] == "WFM")]
            d = trial_strategy(g, t.onset_frame, 2.0, 0.05)
            decisions.append((d["strategy"].lower(), truth[(pid, t.trial)]))
    agree = np.mean([a == b for a, b in decisions])
    print(f"\nstrategy agreement {100 * agree:.0f}% over {len(decisions)} large-left trials: {decisions}")
    assert len(decisions) == 4 * N_PARTICIPANTS and agree >= 0.95


def test_counterbalance_trial_is_a_start_that_converges(root, cohort, tmp_path):
    """As in the thesis: a counterbalance trial, in model coordinates and resampled to the mesh,
    is an initial guess; from it alone the S'' c̄ = 1 upper point converges."""
    truth = pd.read_csv(cohort / "truth" / "trials_truth.tsv", sep="\t")
    fbos = truth[truth["strategy"].str.lower() == "fbos"].iloc[0]
    cfg = tmp_path / "study.yaml"
    cfg.write_text(f"dataset: {{participants: {cohort / 'participants.tsv'}, "
                   f"trials: {cohort / 'trials.tsv'}, root: {cohort}}}\n"
                   f"markerset: {root / 'config/markersets/thesis.yaml'}\n"
                   f"segment_model: {root / 'config/segment_models/winter_variants.yaml'}\n")
    guess, processed = tmp_path / "guess.csv", tmp_path / fbos["participant"]
    run = [sys.executable, "-m", "stabmargin", "fsr"]
    # the guess reads what `process` wrote for the participant
    subprocess.run([sys.executable, "-m", "stabmargin", "process", "--config", str(cfg),
                    "--participant", fbos["participant"], "--out-dir", str(processed)],
                   check=True, cwd=root)
    subprocess.run(run + ["trial-guess", "--processed-dir", str(processed), "--trial",
                          fbos["trial"], "--out", str(guess)], check=True, cwd=root)
    q = pd.read_csv(guess)
    assert len(q) == 101 and q["time_s"].iloc[-1] == pytest.approx(1.0)
    assert 0.2 < q["p_x_m"].iloc[-1] < 0.3      # the 0.26 m leftward platform displacement
    out = tmp_path / "points.csv"
    subprocess.run(run + ["solve", "--condition", "S_right", "--cbar", "1.0", "--bound", "upper",
                          "--starts", "1", "--trial-guess", str(guess), "--out", str(out)],
                   check=True, cwd=root)
    row = pd.read_csv(out).iloc[0]
    assert row["success"] and row["winning_start"] == "trial"
    assert row["boundary_m"] < row["hof_boundary_m"]  # outside Hof's, as in the thesis
