"""Subject measurements from the C3D PROCESSING group (issue 18): read in SI, the participant
sheet winning, each value's source in the QC table, a file without the group not an error.

The files are copies of BTKData's Plug-in Gait walk with PROCESSING values rewritten by ezc3d
into ``tmp_path`` (the original holds Bodymass 47.5, Height 1505, LLegLength/RLegLength 800,
LKneeWidth/RKneeWidth 105, LAnkleWidth/RAnkleWidth 55, InterAsisDistance 199.9, mm and kg).
"""
import math

import ezc3d
import numpy as np
import pandas as pd
import pytest

from stabmargin.config import load_config
from stabmargin.io.c3d import read_c3d
from stabmargin.io.processing import read_processing
from stabmargin.io.sheets import load_sheets
from stabmargin.kinematics.landmarks import LandmarkResolver, MarkerSet, MarkerSetError
from stabmargin.pipeline.participant import process_participant

WALK = "data/real/btk-pig/PiG_Motion-FlatFoot-Full.c3d"
PEOPLE = ("participant\tsex\tage_y\theight_m\tmass_kg\ttrochanteric_height_m\tmarker_diameter_m\t"
          "knee_width_left_m\tleg_length_m\tnotes\n")


def rewritten(root, out, values: dict | None = None, rename: dict | None = None,
              drop_group: bool = False):
    """A copy of the BTKData walk with PROCESSING parameters set (mm/kg as Vicon writes them),
    renamed (old -> new name) or the whole group removed."""
    c3d = ezc3d.c3d(str(root / WALK))
    group = c3d["parameters"]["PROCESSING"]
    for old, new in (rename or {}).items():
        value = group.pop(old)["value"]
        c3d.add_parameter("PROCESSING", new, [float(np.ravel(value)[0])])
    group = c3d["parameters"]["PROCESSING"]
    for key, value in (values or {}).items():
        if key in group:
            group[key]["value"] = [value]
        else:
            c3d.add_parameter("PROCESSING", key, [value])
    if drop_group:
        del c3d["parameters"]["PROCESSING"]
    c3d.write(str(out))
    return out


def test_values_are_read_in_si_under_either_spelling(root, tmp_path):
    path = rewritten(root, tmp_path / "walk.c3d",
                     values={"Bodymass": 72.5, "Height": 1801.0, "MarkerDiameter": 14.0,
                             "InterAsisDistance": 0.0, "LeftLegLength": 912.0},
                     rename={"LLegLength": "LeftLegLength"})
    values = read_processing(path)
    assert values["mass_kg"] == pytest.approx(72.5)
    assert values["height_m"] == pytest.approx(1.801)
    assert values["marker_diameter_m"] == pytest.approx(0.014)
    assert values["leg_length_left_m"] == pytest.approx(0.912)   # spelled LeftLegLength
    assert values["leg_length_right_m"] == pytest.approx(0.800)  # RLegLength
    assert values["knee_width_left_m"] == pytest.approx(0.105)
    assert values["ankle_width_right_m"] == pytest.approx(0.055)
    assert "inter_asis_distance_m" not in values  # Vicon's 0: not measured
    # the marker reader carries the same values, read once with the markers
    assert read_c3d(path, markers=["LASI"]).meta["processing"] == values


def test_a_file_without_processing_is_not_an_error(root, tmp_path):
    path = rewritten(root, tmp_path / "bare.c3d", drop_group=True)
    assert read_processing(path) == {}
    data = read_c3d(path)
    assert data.meta["processing"] == {}
    # ... until a Plug-in Gait point needs a measurement: the error names it and the file
    ms = MarkerSet.from_yaml(root / "config/markersets/plugin_gait.yaml")
    resolver = LandmarkResolver(ms, data, subject={"marker_diameter_m": 0.014})
    with pytest.raises(MarkerSetError, match=r"bare\.c3d.*'knee_width_left_m'.*pig_knee_left"):
        resolver("pig_knee_left")


@pytest.fixture
def processed(root, tmp_path):
    """One participant with the rewritten walk: the sheet gives the marker diameter, the left
    knee width (110 mm against the file's 105) and a leg length for omega0; mass and height
    are empty, so they come from the file (72.5 kg, 1.801 m)."""
    data = tmp_path / "data"
    data.mkdir()
    rewritten(root, data / "walk.c3d", values={"Bodymass": 72.5, "Height": 1801.0})
    (data / "participants.tsv").write_text(PEOPLE + "S01\t\t\t\t\t\t0.016\t0.110\t0.90\t\n")
    (data / "trials.tsv").write_text(
        "participant\ttrial\tfile\tcondition\tdirection\tmagnitude\tinclude\treason\n"
        "S01\twalk\twalk.c3d\tgait\t\t\ttrue\t\n")
    cfg = load_config(root / "config" / "config.plugin_gait.yaml")
    cfg["dataset"].update(participants=str(data / "participants.tsv"),
                          trials=str(data / "trials.tsv"), root=str(data))
    for key in ("markerset", "segment_model"):
        cfg[key] = str(root / cfg[key])
    people, trials = load_sheets(data / "participants.tsv", data / "trials.tsv", data)
    return process_participant(cfg, people.iloc[0], trials)


def test_the_sheet_wins_and_the_qc_names_each_source(processed):
    qc = processed["qc"].iloc[0]
    assert qc["subject_knee_width_left_m"] == pytest.approx(0.110)
    assert qc["subject_knee_width_left_m_source"] == "participant sheet"
    assert qc["subject_knee_width_right_m"] == pytest.approx(0.105)
    assert qc["subject_knee_width_right_m_source"] == "C3D PROCESSING (trial 'walk')"
    assert qc["subject_mass_kg"] == pytest.approx(72.5)
    assert qc["subject_height_m"] == pytest.approx(1.801)
    assert qc["subject_mass_kg_source"] == "C3D PROCESSING (trial 'walk')"
    assert qc["subject_marker_diameter_m_source"] == "participant sheet"
    assert qc["subject_hand_thickness_left_m_source"] == "C3D PROCESSING (trial 'walk')"
    # the value used is the sheet's: the chord function puts the knee centre at
    # knee width / 2 + marker radius from KNE (55 + 8 mm), not the file's 52.5 + 8 mm
    pts = processed["points"]
    one = pts[pts["point"].isin(["pig_knee_left", "LKNE", "pig_knee_right", "RKNE"])]
    xyz = {p: g[["x_m", "y_m", "z_m"]].to_numpy() for p, g in one.groupby("point", observed=True)}
    np.testing.assert_allclose(np.linalg.norm(xyz["pig_knee_left"] - xyz["LKNE"], axis=1),
                               0.063, atol=1e-9)
    np.testing.assert_allclose(np.linalg.norm(xyz["pig_knee_right"] - xyz["RKNE"], axis=1),
                               0.0605, atol=1e-9)


def test_a_sheet_leg_length_sets_omega0(processed):
    """Hof's omega0 = sqrt(g / leg_length_m) on both axes where the sheet gives leg_length_m."""
    qc = processed["qc"].iloc[0]
    assert qc["omega0_ap_rad_s"] == pytest.approx(math.sqrt(9.81 / 0.90))
    assert qc["omega0_ml_rad_s"] == pytest.approx(math.sqrt(9.81 / 0.90))
    assert qc["omega0_length"] == "leg_length_m (participant sheet)"
    assert set(processed["outcomes"]["model"]) == {"WFM", "NAr", "HTP", "CoMp", "PiG"}
    assert isinstance(processed["qc"], pd.DataFrame)


def test_static_trials_are_searched_first_and_only_positive_values_count():
    from stabmargin.markers import MarkerData
    from stabmargin.pipeline.subject import subject_measurements

    def trial(processing):
        return MarkerData(np.zeros((1, 0, 3)), [], 100.0, meta={"processing": processing})
    trials = pd.DataFrame({"trial": ["walk", "static"], "condition": ["gait", "static"]})
    data = {"walk": trial({"knee_width_left_m": 0.120, "inter_asis_distance_m": 0.25}),
            "static": trial({"knee_width_left_m": 0.105})}  # Vicon's 0 is never read
    person = pd.Series({"participant": "S01", "mass_kg": 70.0, "height_m": np.nan})
    values, qc = subject_measurements(person, trials, data)
    assert values == {"mass_kg": 70.0, "knee_width_left_m": 0.105, "inter_asis_distance_m": 0.25}
    assert qc["knee_width_left_m_source"] == "C3D PROCESSING (trial 'static')"
    assert qc["inter_asis_distance_m_source"] == "C3D PROCESSING (trial 'walk')"
    assert qc["mass_kg_source"] == "participant sheet"
    assert np.isnan(qc["height_m"]) and qc["height_m_source"] == "none"
    assert "ankle_width_left_m" not in qc  # neither source: not in the QC table
