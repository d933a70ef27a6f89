"""The Plug-in Gait CoM model (``segment_models/plugin_gait.yaml``; ``plugin_gait_nexus14.yaml``
adds Nexus 1.4's definition) against Vicon's own outputs.

Independent truths: each real file's ``CentreOfMass`` point and its Plug-in Gait segment outputs
(``LFEO`` ... : origin ``O`` and axis points ``A``/``L``/``P`` of every segment), written by
Vicon Nexus. What they showed (figures printed by the tests):

- BTKData's two walks (Nexus 1.4.116): ``CentreOfMass`` is Dempster's masses placed at each
  segment's *origin* (pelvis mid-ASIS, knee centre for the femur, ankle centre for tibia and
  foot, elbow centre for the humerus, wrist centre for the radius, hand end, thorax origin, front
  head midpoint) — reproduced to 0.01 mm from the files' own segment outputs
  (:func:`test_nexus_1_4_centre_of_mass_is_the_mass_weighted_mean_of_segment_origins`). It is no
  physical CoM; the variant ``PiG_origins`` reproduces it, which checks the tool's Plug-in Gait
  joint centres against Vicon's.
- pyCGM's movement trial (Nexus 2.6.1): ``CentreOfMass`` is Dempster's segment CoMs (variant
  ``PiG``). Segment by segment (each segment's CoM refitted as a free point fixed in Vicon's own
  segment frame, the others as defined): only the thorax mattered — with the thorax CoM on the
  moving C7 → L5 line the SD was 0.6-1.0 mm; fixed in the thorax frame ("L5 localised to the
  thorax") it is 0.1-0.5 mm. The offset left (+1.8, +1.6, +3.6 mm) is the thorax's and head's
  localisation: a free head point absorbs it, at (72, 11, 10) mm in Vicon's head frame, near
  Vicon's 0.52 head lengths (81 mm) along the head's x axis from an origin the guide does not
  tie to the head markers (here 46 mm below them); the tool keeps the four head markers' centre.
"""
from pathlib import Path

import numpy as np
import pytest

from stabmargin.io.c3d import read_c3d
from stabmargin.io.processing import read_processing
from stabmargin.kinematics.landmarks import LandmarkResolver, MarkerSet
from stabmargin.kinematics.segments import SegmentModel
from stabmargin.pipeline.trial import TrialSettings, kinematics, model_series
from tests.unit.test_com import vendor_comparison

# file -> (the variant that is Vicon's CentreOfMass definition in that file's Nexus version,
# marker diameter in m). The diameters are not in the files' PROCESSING groups; they are what the
# files' own outputs imply: |LFEO - LKNE| - LKneeWidth / 2 = 8.0 mm (BTKData) and 7.0 mm (pyCGM),
# the marker radius (also |TRXO - CLAV|).
VENDOR = {"data/real/btk-pig/PiG_Motion-FlatFoot-Full.c3d": ("PiG_origins", 0.016),
          "tests/data/btk-pig/PiG_Motion-FlatFoot-Hole.c3d": ("PiG_origins", 0.016),
          "data/real/pycgm/Movement_trial.c3d": ("PiG", 0.014)}
# Bounds (issue 19): per lab axis, progression removed
SD_BOUND_M, OFFSET_BOUND_M, R_ML_BOUND = 0.003, 0.010, 0.998

# Dempster's masses as Plug-in Gait applies them, per Vicon segment prefix
PIG_MASS = {"PEL": 0.142, "LFE": 0.1, "RFE": 0.1, "LTI": 0.0465, "RTI": 0.0465, "LFO": 0.0145,
            "RFO": 0.0145, "LHU": 0.028, "RHU": 0.028, "LRA": 0.016, "RRA": 0.016,
            "LHN": 0.006, "RHN": 0.006, "HED": 0.081, "TRX": 0.355}


@pytest.fixture(scope="module")
def setup(root):
    return (MarkerSet.from_yaml(root / "config/markersets/plugin_gait.yaml"),
            # the example's model (Winter variants + PiG) extended by Nexus 1.4's definition
            SegmentModel.from_yaml(root / "config/segment_models/plugin_gait_nexus14.yaml"))


def subject(root, trial: str) -> dict:
    return {**read_processing(root / trial), "marker_diameter_m": VENDOR[trial][1]}


@pytest.fixture(scope="module")
def trials(root, setup) -> dict:
    """Per trial: every variant's CoM of the tool's trial chain (filtered), the file's own
    ``CentreOfMass`` (m) and the frame rate."""
    ms, model = setup
    out = {}
    for trial in VENDOR:
        data = read_c3d(root / trial, markers=ms.referenced_markers())
        kin = kinematics(data, ms, TrialSettings(), subject=subject(root, trial))
        series = model_series(kin, model, TrialSettings(), troch_height_m=0.85)
        vendor = read_c3d(root / trial, markers=["CentreOfMass"]).marker("CentreOfMass")
        out[trial] = {v: s["com"] for v, s in series.items() if not v.startswith("_")}, vendor, \
            kin.data.rate_hz
    return out


def within(result: dict) -> bool:
    return (all(m["sd_m"] < SD_BOUND_M and abs(m["offset_m"]) < OFFSET_BOUND_M
                for m in result.values()) and result["y"]["r"] > R_ML_BOUND)


def show(trial: str, variant: str, result: dict) -> None:
    for axis, m in result.items():
        print(f"{Path(trial).name} {variant} {axis}: offset {1000 * m['offset_m']:+6.1f} mm | "
              f"progression removed: SD of difference {1000 * m['sd_m']:.2f} mm, r = {m['r']:.4f}"
              f" (vendor SD {1000 * m['vendor_sd_m']:.1f} mm) | {m['n']} frames")


@pytest.mark.parametrize("trial", VENDOR, ids=lambda p: Path(p).stem)
def test_plug_in_gait_com_against_the_vendor_centre_of_mass(trials, trial):
    """The file's Nexus definition within SD 3 mm, |offset| 10 mm per axis and r_ML > 0.998;
    the other definition printed beside it."""
    coms, vendor, rate = trials[trial]
    variant = VENDOR[trial][0]
    print()
    for v in ("PiG", "PiG_origins", "WFM"):
        show(trial, v, vendor_comparison(coms[v], vendor, rate))
    result = vendor_comparison(coms[variant], vendor, rate)
    assert all(m["n"] > 0.8 * len(vendor) for m in result.values())
    for axis, m in result.items():
        assert m["sd_m"] < SD_BOUND_M, axis
        assert abs(m["offset_m"]) < OFFSET_BOUND_M, axis
    assert result["y"]["r"] > R_ML_BOUND


@pytest.mark.parametrize("trial", VENDOR, ids=lambda p: Path(p).stem)
def test_the_bounds_reject_swapped_mirrored_axes_and_the_other_definition(trials, trial):
    """Not vacuous: the same CoM with x and y swapped, or mirrored left-right about its mean,
    fails; so does the other Nexus version's definition, and the Winter full model."""
    coms, vendor, rate = trials[trial]
    mine = coms[VENDOR[trial][0]]
    mirrored = mine.copy()
    mirrored[:, 1] = 2 * np.nanmean(mine[:, 1]) - mine[:, 1]
    assert within(vendor_comparison(mine, vendor, rate))
    assert not within(vendor_comparison(mine[:, [1, 0, 2]], vendor, rate))
    assert not within(vendor_comparison(mirrored, vendor, rate))
    other = "PiG" if VENDOR[trial][0] == "PiG_origins" else "PiG_origins"
    assert not within(vendor_comparison(coms[other], vendor, rate))
    assert not within(vendor_comparison(coms["WFM"], vendor, rate))


class ViconOutputs:
    """A file's Plug-in Gait outputs: segment frames and ``CentreOfMass`` (mm, as written)."""

    def __init__(self, path):
        labels = ["CentreOfMass", "LFHD", "RFHD", "LASI", "RASI"] + [
            s + k for s in PIG_MASS for k in "OALP"]
        self.data = read_c3d(path, markers=labels)

    def __call__(self, label):
        return 1000 * self.data.marker(label)


@pytest.mark.parametrize("trial", list(VENDOR)[:2], ids=lambda p: Path(p).stem)
def test_nexus_1_4_centre_of_mass_is_the_mass_weighted_mean_of_segment_origins(root, trial):
    """From Vicon's own outputs alone (no code of the tool): Nexus 1.4's ``CentreOfMass`` is
    Σ m_i × origin_i (foot at the ankle centre ``LTIO``, head at the front head markers' midpoint,
    pelvis at mid-ASIS), to 0.1 mm (0.03-0.05 mm measured)."""
    v = ViconOutputs(root / trial)
    origins = {s: v(s + "O") for s in PIG_MASS}
    origins["LFO"], origins["RFO"] = v("LTIO"), v("RTIO")
    origins["HED"] = 0.5 * (v("LFHD") + v("RFHD"))
    origins["PEL"] = 0.5 * (v("LASI") + v("RASI"))
    predicted = sum(PIG_MASS[s] * origins[s] for s in PIG_MASS)
    err = np.linalg.norm(predicted - v("CentreOfMass"), axis=1)
    print(f"\n{Path(trial).name}: |sum m x origin - CentreOfMass| max {np.nanmax(err):.3f} mm")
    assert np.nanmax(err) < 0.1


# Tool point -> Vicon output it should equal, and the tolerance (mm)
JOINT_CENTRES = {"pig_hip_{s}": ("{S}FEP", 0.1), "pig_knee_{s}": ("{S}FEO", 0.1),
                 "pig_ankle_{s}": ("{S}TIO", 0.1), "pig_wrist_{s}": ("{S}RAO", 0.5),
                 "pig_hand_end_{s}": ("{S}HNO", 0.5), "pig_elbow_{s}": ("{S}HUO", 6.0),
                 "pig_shoulder_{s}": ("{S}CLO", 10.0)}


@pytest.mark.parametrize("trial", VENDOR, ids=lambda p: Path(p).stem)
def test_plug_in_gait_joint_centres_equal_vicons(root, setup, trial):
    """Joint centres from the raw markers against Vicon's segment outputs: hip (Davis), knee and
    ankle (chord function) to 0.1 mm; wrist and hand to 0.5 mm; the elbow inherits the shoulder's
    difference (Vicon's shoulder wand is not reproduced; shoulder 3-8 mm)."""
    ms, _ = setup
    data = read_c3d(root / trial, markers=ms.referenced_markers())
    resolver = LandmarkResolver(ms, data, subject=subject(root, trial))
    v = ViconOutputs(root / trial)
    extra = read_c3d(root / trial, markers=[f"{S}{k}" for S in "LR" for k in ("FEP", "CLO")])
    print()
    for mine, (theirs, tol_mm) in JOINT_CENTRES.items():
        for s, S in (("left", "L"), ("right", "R")):
            label = theirs.format(S=S)
            ref = 1000 * extra.marker(label) if extra.has(label) else v(label)
            err = np.linalg.norm(1000 * resolver(mine.format(s=s)) - ref, axis=1)
            print(f"{Path(trial).name} {mine.format(s=s)} vs {label}: mean {np.nanmean(err):.2f} "
                  f"mm, max {np.nanmax(err):.2f} mm")
            assert np.nanmax(err) < tol_mm, (mine, s)


def test_the_methods_text_states_the_plug_in_gait_model_only_where_it_is_used(root):
    from stabmargin.config import load_config
    from stabmargin.report.methods import methods_text
    for config, expected in (("config.plugin_gait.yaml", True), ("config.yaml", False)):
        cfg = load_config(root / "config" / config)
        text = " ".join(methods_text(cfg, SegmentModel.from_yaml(root / cfg["segment_model"])))
        assert ("Davis et al. (1991)" in text) is expected, config
        assert "leg_length_m" in text


def test_the_winter_variants_knee_and_ankle_use_the_subjects_widths_where_known(root):
    """The Plug-in Gait marker set's knee/ankle centres (those of WFM, NAr, HTP): Plug-in Gait's
    chord-function centres where the subject's widths and marker diameter are known, the fixed
    medial offsets of the lateral markers where they are not."""
    trial = "data/real/pycgm/Movement_trial.c3d"
    ms = MarkerSet.from_yaml(root / "config/markersets/plugin_gait.yaml")
    data = read_c3d(root / trial, markers=ms.referenced_markers())
    known = LandmarkResolver(ms, data, subject=subject(root, trial))
    unknown = LandmarkResolver(ms, data, subject={})
    for joint, lateral, medial_to, offset_m in (("knee", "LKNE", "RKNE", 0.05),
                                                ("ankle", "LANK", "RANK", 0.035)):
        np.testing.assert_array_equal(known(f"{joint}_left"), known(f"pig_{joint}_left"))
        a, b = data.marker(lateral), data.marker(medial_to)
        direction = (b - a) / np.linalg.norm(b - a, axis=1, keepdims=True)
        np.testing.assert_allclose(unknown(f"{joint}_left"), a + offset_m * direction, atol=1e-12)
        moved = np.nanmedian(np.linalg.norm(known(f"{joint}_left") - unknown(f"{joint}_left"), axis=1))
        print(f"{joint}: chord-function centre {1000 * moved:.1f} mm from the fixed offset's")
        assert moved > 1e-3
