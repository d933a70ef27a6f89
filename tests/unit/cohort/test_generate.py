"""The generated cohort (one participant): output contract, readers, truth and accuracy."""
from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from stabmargin.kinematics.segments import SegmentModel
from stabmargin.config import CHECKOUT as ROOT
from stabmargin.cohort.skeleton import MOTION_MARKERS, PLATFORM_MARKERS, STATIC_ONLY_MARKERS
from stabmargin.kinematics.com import variant_coms
from stabmargin.io.c3d import read_c3d
from stabmargin.kinematics.landmarks import LandmarkResolver, MarkerSet, calibrate_clusters
from stabmargin.kinematics.filtering import central_difference, fill_gaps, lowpass

MARKERSET = MarkerSet.from_yaml(ROOT / "config" / "markersets" / "thesis.yaml")
MODEL = SegmentModel.from_yaml(ROOT / "config" / "segment_models" / "winter_variants.yaml")


@pytest.fixture(scope="module")
def sheets(cohort_dir):
    read = lambda p: pd.read_csv(cohort_dir / p, sep="\t", keep_default_na=False)
    return read("participants.tsv"), read("trials.tsv"), read("truth/trials_truth.tsv")


def _prepared(path):
    data = read_c3d(path)
    filled, _ = fill_gaps(data.points_m, 10)
    data.points_m, _ = lowpass(filled, 6.0, data.rate_hz)
    return data


def test_sheets_follow_the_contract(sheets, cohort_dir):
    part, trials, truth = sheets
    assert list(part.columns) == ["participant", "sex", "age_y", "height_m", "mass_kg",
                                  "trochanteric_height_m", "notes"]
    assert part.participant.tolist() == ["P01"] and part.trochanteric_height_m.iloc[0] > 0.7
    assert list(trials.columns) == ["participant", "trial", "file", "condition", "direction",
                                    "magnitude", "include", "reason"]
    assert len(trials) == 22 and trials.file.map(lambda f: (cohort_dir / f).is_file()).all()
    assert trials.groupby(["condition", "magnitude"]).size().to_dict() == {
        ("perturbation", "large"): 4, ("perturbation", "small"): 16, ("quiet", ""): 1,
        ("static", ""): 1}
    assert set(trials.loc[trials.magnitude == "large", "direction"]) == {"left"}
    raw = (cohort_dir / "trials.tsv").read_text().splitlines()
    assert all(line.split("\t")[6] == "true" for line in raw[1:])
    assert {"participant", "trial", "onset_frame", "strategy", "stepped", "step_onset_frame",
            "peak_platform_velocity_frame"} <= set(truth.columns)
    assert set(truth.strategy) <= {"fbos", "dbos", "none"}
    assert (truth.loc[truth.trial.str.contains("small"), "strategy"] == "none").all()


def test_c3d_files_open_in_two_readers_with_the_same_values(sheets, cohort_dir):
    c3d = pytest.importorskip("c3d")
    _, trials, _ = sheets
    for file in trials.file.iloc[[0, 1, 5, 21]]:
        data = read_c3d(cohort_dir / file)
        with open(cohort_dir / file, "rb") as handle:
            reader = c3d.Reader(handle)
            labels = [s.strip() for s in reader.point_labels]
            frames = np.array([p for _, p, _ in reader.read_frames()])
        assert reader.first_frame == 1 and reader.point_rate == 100.0
        xyz = frames[:, :, :3] / 1000.0
        xyz[frames[:, :, 3] < 0] = np.nan
        assert labels == data.labels and data.meta["units_in_file"] == "mm"
        np.testing.assert_allclose(xyz, data.points_m, atol=1e-6)   # float32 storage


def test_marker_sets_durations_and_gaps(sheets, cohort_dir):
    _, trials, truth = sheets
    for _, row in trials.iterrows():
        data = read_c3d(cohort_dir / row.file)
        static = row.condition == "static"
        assert data.labels == MOTION_MARKERS + (STATIC_ONLY_MARKERS if static else [])
        missing = np.isnan(data.points_m).any(axis=2)
        assert not missing[:, [data.index(m) for m in PLATFORM_MARKERS]].any()
        if static:
            assert not missing.any() and 2.0 <= data.n_frames / 100 <= 3.0
        elif row.condition == "quiet":
            assert data.n_frames == 1000
        else:
            onset = truth.set_index("trial").loc[row.trial, "onset_frame"]
            assert data.n_frames >= 400 and 85 <= int(onset) <= 125
    gaps = pd.read_csv(cohort_dir / "truth" / "gaps.tsv", sep="\t")
    assert len(gaps) > 20 and (gaps.n_frames > 10).any() and (gaps.n_frames <= 10).mean() > 0.7
    assert not gaps.marker.str.startswith("PLT").any()


def test_wfm_com_error_against_the_independent_truth_is_what_the_published_errors_allow(
        sheets, cohort_dir):
    """The truth is the simulated body's own (de Leva 1996 links, hip joint centres off
    Harrington's prediction by a published error); the pipeline's WFM (Winter's table on
    Harrington's hip centres) carries both errors. The bounds and their reasons are those of
    ``tests/workflow/test_cohort_chain.py`` (see there): horizontal RMS < 15 mm, 3-D < 45 mm."""
    _, trials, _ = sheets
    calibration = calibrate_clusters(MARKERSET, _prepared(cohort_dir / trials.file.iloc[0]))
    for _, row in trials.iterrows():
        data = _prepared(cohort_dir / row.file)
        com = variant_coms(MODEL, LandmarkResolver(MARKERSET, data, calibration))["WFM"]
        truth = pd.read_parquet(cohort_dir / "truth" / f"P01_{row.trial}.parquet")
        err = com - truth[["com_x_m", "com_y_m", "com_z_m"]].to_numpy()
        valid = ~np.isnan(err).any(axis=1)
        assert valid.mean() > 0.8, row.trial
        err = err[valid]
        assert np.sqrt(np.mean(np.sum(err[:, :2] ** 2, axis=1))) < 0.015, row.trial
        assert 0.005 < np.sqrt(np.mean(np.sum(err ** 2, axis=1))) < 0.045, row.trial


def test_detected_onset_within_two_frames(sheets, cohort_dir):
    _, trials, truth = sheets
    onsets = truth.set_index("trial")["onset_frame"]
    for _, row in trials[trials.condition == "perturbation"].iterrows():
        data = read_c3d(cohort_dir / row.file)
        plate = data.points_m[:, [data.index(m) for m in PLATFORM_MARKERS], :2].mean(axis=1)
        speed = np.linalg.norm(central_difference(lowpass(plate, 6.0, 100.0)[0], 100.0), axis=1)
        speed[:10] = 0.0
        detected = data.first_frame + int(np.flatnonzero(speed > 0.05 * np.nanmax(speed))[0])
        assert abs(detected - int(onsets[row.trial])) <= 2, row.trial


def test_truth_tables_are_consistent(sheets, cohort_dir):
    _, trials, truth = sheets
    row = truth.set_index("trial").loc["bwd_small_1"]
    t = pd.read_parquet(cohort_dir / "truth" / "P01_bwd_small_1.parquet")
    onset = int(row.onset_frame)
    assert t.frame.iloc[0] == 1 and np.allclose(np.diff(t.time_s), 0.01)
    x = t.platform_x_m.to_numpy()
    assert np.all(x[:onset] == 0) and x[onset] < 0 and x[-1] == pytest.approx(-0.09)
    v = np.gradient(x, 0.01)
    assert abs(int(np.argmin(v)) + 1 - int(row.peak_platform_velocity_frame)) <= 1
    seg = [c for c in t.columns if c.startswith("seg_") and c.endswith("_x_m")]
    assert len(seg) == 16                              # de Leva's links, not Winter's segments
    links = pd.read_csv(cohort_dir / "truth" / "links.tsv", sep="\t").set_index("link")
    assert links.mass_kg.sum() == pytest.approx(sheets[0].mass_kg.iloc[0], abs=1e-9)
    rebuilt = sum(links.mass_kg[c[4:-4]] * t[c] for c in seg) / links.mass_kg.sum()
    np.testing.assert_allclose(rebuilt, t.com_x_m, atol=1e-12)
    assert (t.bos_ap_max_m - t.bos_ap_min_m).between(0.2, 0.35).all()
    assert (t.bos_ml_max_m - t.bos_ml_min_m).between(0.2, 0.45).all()


def _foot_travel(data, markers, platform):
    """Largest horizontal displacement (m) of any of ``markers`` relative to the platform."""
    plate = data.points_m[:, [data.index(m) for m in PLATFORM_MARKERS], :2].mean(axis=1)
    rel = np.stack([data.marker(m)[:, :2] - plate for m in markers], axis=1)
    return np.nanmax(np.linalg.norm(rel - np.nanmedian(rel[:50], axis=0), axis=-1))


def test_step_moves_a_foot_and_counterbalance_keeps_the_stance_foot(sheets, cohort_dir):
    _, trials, truth = sheets
    large = truth[truth.trial.str.contains("large")].set_index("trial")
    assert set(large.strategy) <= {"fbos", "dbos"}
    feet = {"L": ["LHEE", "LMT5", "LTOE"], "R": ["RHEE", "RMT5", "RTOE"]}
    for name, r in large.iterrows():
        data = read_c3d(cohort_dir / f"P01/P01_{name}.c3d")
        if r.strategy == "dbos":
            assert str(r.stepped) == "True" and int(r.step_onset_frame) > int(r.onset_frame)
            assert _foot_travel(data, feet["L"], PLATFORM_MARKERS) > 0.10
        assert _foot_travel(data, feet["R"], PLATFORM_MARKERS) < 0.01


def test_responses_are_in_realistic_ranges(sheets, cohort_dir):
    """Guards on realism: quiet-stance sway, direction and size of the CoM response."""
    def rel_com(trial):
        t = pd.read_parquet(cohort_dir / "truth" / f"P01_{trial}.parquet")
        return (t[["com_x_m", "com_y_m"]].to_numpy() - t[["platform_x_m", "platform_y_m"]].to_numpy(), t)
    quiet, t = rel_com("quiet")
    assert 0.002 < quiet[:, 0].std() < 0.012 and 0.0008 < quiet[:, 1].std() < 0.006
    assert 0.52 < t.com_z_m.mean() / sheets[0].height_m[0] < 0.62   # Winter: CoM at ~0.55-0.57 H
    onset = sheets[2].set_index("trial")["onset_frame"]
    for trial, axis, sign in (("bwd_small_1", 0, 1), ("fwd_small_1", 0, -1),
                              ("left_small_1", 1, -1), ("right_small_1", 1, 1)):
        c, _ = rel_com(trial)
        o = int(onset[trial]) - 1
        d = c[o:o + 40, axis] - c[o, axis]          # acceleration phase and just after
        peak = d[np.argmax(np.abs(d))]
        assert np.sign(peak) == sign and 0.005 < abs(peak) < 0.12, trial   # body lags the platform
