import numpy as np
import pytest
import yaml

from stabmargin.kinematics.segments import SegmentModel
from stabmargin.pipeline.participant import process_participant
from stabmargin.kinematics.com import variant_coms
from stabmargin.io.c3d import read_c3d
from stabmargin.kinematics.landmarks import MarkerSet
from stabmargin.io.sheets import load_sheets
from stabmargin.stability.margins import extrapolated_com, margin_of_stability
from stabmargin.pipeline.trial import TrialSettings, kinematics, model_series

SPEC_TABLE = {  # study1-com-models.md, step 4 (three decimals)
    "NAr": {"head": 0.090, "trunk_1": 0.087, "trunk_2_3": 0.159, "trunk_4": 0.151,
            "pelvis": 0.158, "thigh_left": 0.110, "shank_foot_left": 0.067},
    "HTP": {"head": 0.140, "trunk_1": 0.134, "trunk_2_3": 0.247, "trunk_4": 0.234, "pelvis": 0.245},
    "CoMp": {"pelvis": 1.0},
}


@pytest.fixture(scope="module")
def model(root):
    return SegmentModel.from_yaml(root / "config/segment_models/winter_variants.yaml")


def test_renormalised_fractions_sum_to_one_and_match_the_spec(model):
    for variant in model.variants:
        assert sum(model.mass_fractions(variant).values()) == pytest.approx(1.0, abs=1e-12)
    assert sum(s.mass_fraction for s in model.segments.values()) == pytest.approx(1.0, abs=1e-9)
    for variant, table in SPEC_TABLE.items():
        fractions = model.mass_fractions(variant)
        for segment, value in table.items():
            assert fractions[segment] == pytest.approx(value, abs=0.0015), (variant, segment)


def test_a_fifth_variant_from_yaml_needs_no_code(root, tmp_path):
    spec = yaml.safe_load((root / "config/segment_models/winter_variants.yaml").read_text())
    spec["variants"]["legs"] = {"description": "legs only",
                                "segments": ["thigh_left", "thigh_right", "shank_foot_left", "shank_foot_right"]}
    path = tmp_path / "five.yaml"
    path.write_text(yaml.safe_dump(spec))
    five = SegmentModel.from_yaml(path)
    fractions = five.mass_fractions("legs")
    assert fractions["thigh_left"] == pytest.approx(0.100 / 0.320)
    spec["variants"]["bad"] = {"segments": ["tail"]}
    path.write_text(yaml.safe_dump(spec))
    with pytest.raises(ValueError, match="unknown segments"):
        SegmentModel.from_yaml(path)


def mirrored_posture(model):
    """Landmarks of an arbitrary posture that is mirror-symmetric about the plane y = 0."""
    rng = np.random.default_rng(3)
    points = {}
    for name in sorted(model.landmarks()):
        if name.endswith("_right"):
            continue
        p = rng.normal(size=(5, 3))
        if name.endswith("_left"):
            points[name] = p
            points[name.replace("_left", "_right")] = p * [1, -1, 1]
        else:
            points[name] = p * [1, 0, 1]
    return points


def test_com_of_a_mirror_symmetric_posture_lies_on_the_midline(model):
    points = mirrored_posture(model)
    for variant, com in variant_coms(model, points.__getitem__).items():
        np.testing.assert_allclose(com[:, 1], 0.0, atol=1e-12, err_msg=variant)


def test_xcom_of_a_resting_body_equals_its_com():
    com = np.array([0.1, -0.02, 0.95])
    np.testing.assert_array_equal(extrapolated_com(com, np.zeros(3), 3.1), com)
    assert margin_of_stability(0.05, -0.1, 0.2) == pytest.approx(0.15)


def test_resting_body_in_a_processed_trial(root, model, tmp_path):
    """A static file: the motionless body's xCoM equals its CoM to the filter's precision."""
    d = read_c3d(root / "data/real/btk-pig/PiG_Calibration-FlatFoot-Full.c3d")
    frozen = d.points_m[:1].repeat(200, axis=0)
    d.points_m = frozen
    ms = MarkerSet.from_yaml(root / "config/markersets/plugin_gait.yaml")
    kin = kinematics(d, ms, TrialSettings())
    series = model_series(kin, model, TrialSettings(), troch_height_m=0.85)
    for variant in model.variants:
        s = series[variant]
        np.testing.assert_allclose(s["xcom_ap"][1:-1], s["com"][1:-1, 0], atol=1e-9)
        np.testing.assert_allclose(s["xcom_ml"][1:-1], s["com"][1:-1, 1], atol=1e-9)


def test_plug_in_gait_com_against_the_vendor_centre_of_mass(root, model):
    """Segmental WFM CoM of the BTK Plug-in Gait walking trial vs the file's own CentreOfMass."""
    people, trials = load_sheets(root / "data/real/participants.tsv", root / "data/real/trials.tsv")
    cfg = {"markerset": str(root / "config/markersets/plugin_gait.yaml"),
           "segment_model": str(root / "config/segment_models/winter_variants.yaml")}
    tables = process_participant(cfg, people.iloc[0], trials[trials["participant"] == "BTK01"])
    ts = tables["timeseries"]
    mine = ts[(ts.model == "WFM") & (ts.trial == "walk")][["com_x_m", "com_y_m", "com_z_m"]].to_numpy()
    vendor = read_c3d(root / "data/real/btk-pig/PiG_Motion-FlatFoot-Full.c3d").marker("CentreOfMass")
    ok = ~(np.isnan(mine).any(axis=1) | np.isnan(vendor).any(axis=1))
    assert ok.sum() > 0.8 * len(ok)
    print()
    for i, axis in enumerate("xyz"):
        r = np.corrcoef(mine[ok, i], vendor[ok, i])[0, 1]
        offset_mm = 1000 * np.mean(mine[ok, i] - vendor[ok, i])
        print(f"PiG CentreOfMass {axis}: r = {r:.5f}, mean offset = {offset_mm:+.1f} mm")
        assert r > 0.95
        # different segment definitions (Dempster via PiG vs Winter 13-segment): a few centimetres
        assert abs(offset_mm) < 50
