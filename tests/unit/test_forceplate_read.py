"""Force plates (issue 19): one read of the file for markers and plates, the plate arithmetic
against ezc3d's own extraction, and the FORCE_PLATFORM:ZERO baseline."""
import ezc3d
import numpy as np
import pytest

import stabmargin.io.c3d as c3d_io
from helpers.plates import one_plate_c3d
from stabmargin.config import schema_defaults
from stabmargin.io.forceplates import read_force_plates, read_trial
from stabmargin.pipeline.forceplates import plates_table

REAL = ["btk-pig/PiG_Motion-FlatFoot-Full.c3d", "btk-pig/PiG_Calibration-FlatFoot-Full.c3d",
        "pycgm/Movement_trial.c3d", "pycgm/Static_trial.c3d"]
GRF_N = np.array([30.0, -20.0, 700.0])   # lab frame
COP_MM = np.array([60.0, -30.0])         # lab frame, from the surface centre (the lab origin)
DEPTH_MM = 40.0                          # transducer below the surface
PLATE_TO_LAB = np.diag([1.0, -1.0, -1.0])  # the plate's axes: x = lab x, z down (AMTI)


def _plate_file(path, ptype=2, zero=(1, 0), offset=None, unloaded=0, n_frames=100, k=10,
                cal=None):
    """One marker and one plate, 0.5 m square centred on the lab origin, its axes the lab's.
    Frames ``1..unloaded`` carry no load; the others GRF_N at COP_MM. ``offset`` (6,) is added
    to every sample of the six channels (an amplifier's DC offset; plate axes, N and N·mm).
    Type 4: the channels are ``inv(cal) @ (F, M)``, so that ``cal`` maps them back."""
    force_p = PLATE_TO_LAB.T @ GRF_N
    moment_centre_p = np.cross(PLATE_TO_LAB.T @ [*COP_MM, 0.0], force_p)
    # the channels' moments are about the transducer o, DEPTH_MM below the centre c (plate
    # axes, z down): M_o = M_c + (c - o) × F with c - o = (0, 0, -DEPTH_MM)
    moment_origin_p = moment_centre_p + np.cross([0, 0, -DEPTH_MM], force_p)
    loaded = np.concatenate([force_p, moment_origin_p])
    samples = np.tile(loaded[:, None], (1, n_frames * k))
    samples[:, :unloaded * k] = 0.0
    if ptype == 4:
        samples = np.linalg.solve(cal, samples)
    if offset is not None:
        samples = samples + np.asarray(offset, float)[:, None]
    # x axis = corner 2 -> 1 = lab x, z = x × (corner 4 -> 1) = lab −z
    corners = np.array([[250, -250, 0], [-250, -250, 0], [-250, 250, 0], [250, 250, 0]], float)
    c3d = one_plate_c3d(samples, np.ones((4, 1, n_frames)), ptype, corners, [0.0, 0.0, DEPTH_MM],
                        zero)
    fp = c3d["parameters"]["FORCE_PLATFORM"]
    if cal is not None:
        fp["CAL_MATRIX"]["value"] = np.asarray(cal, float)[:, :, None]
    c3d.write(str(path))
    return path


@pytest.mark.parametrize("name", REAL)
def test_plates_match_ezc3d_extraction_on_the_real_files(root, name):
    path = root / "data/real" / name
    ours = read_force_plates(path, remove_zero_offset=False)
    ref = ezc3d.c3d(str(path), extract_forceplat_data=True)["data"]["platform"]
    assert ours.n_plates == len(ref) >= 2
    for i, plate in enumerate(ref):  # these files: N and mm
        np.testing.assert_allclose(ours.forces_n[:, i], plate["force"].T, atol=1e-9)
        np.testing.assert_allclose(ours.moments_nm[:, i], plate["moment"].T / 1000, atol=1e-9)
        np.testing.assert_allclose(ours.corners_m[i], plate["corners"].T / 1000, atol=1e-12)
        loaded = ours.forces_n[:, i, 2] > 20
        np.testing.assert_allclose(ours.cop_m[loaded, i],
                                   plate["center_of_pressure"].T[loaded] / 1000, atol=1e-9)


def test_a_type4_plate_applies_its_calibration_matrix(tmp_path):
    rng = np.random.default_rng(4)
    cal = np.eye(6) + 0.05 * rng.standard_normal((6, 6))
    path = _plate_file(tmp_path / "t4.c3d", ptype=4, cal=cal)
    ours = read_force_plates(path)
    # the file stores CAL_MATRIX in float32: the applied load comes back to 1e-4 of it
    np.testing.assert_allclose(ours.forces_n[:, 0], np.tile(GRF_N, (1000, 1)), atol=1e-3)
    np.testing.assert_allclose(ours.cop_m[:, 0, :2], np.tile(COP_MM / 1000, (1000, 1)), atol=1e-6)
    ref = ezc3d.c3d(str(path), extract_forceplat_data=True)["data"]["platform"][0]
    np.testing.assert_allclose(ours.forces_n[:, 0], ref["force"].T, atol=1e-9)
    np.testing.assert_allclose(ours.moments_nm[:, 0], ref["moment"].T / 1000, atol=1e-9)


def test_markers_and_plates_come_from_one_read(root, monkeypatch):
    calls = []
    init = ezc3d.c3d.__init__

    def counting(self, *args, **kwargs):
        calls.append(args)
        init(self, *args, **kwargs)

    monkeypatch.setattr(ezc3d.c3d, "__init__", counting)
    path = root / "data/real/btk-pig/PiG_Motion-FlatFoot-Full.c3d"
    data, plates = read_trial(path, markers=["LHEE", "RHEE"])
    assert len(calls) == 1
    assert data.labels == ["LHEE", "RHEE"] and plates.n_plates == 2
    assert plates.forces_n.shape[0] == data.n_frames * plates.samples_per_frame
    calls.clear()
    assert read_trial(path, force_plates=False)[1] is None and len(calls) == 1


OFFSET = [5.0, -3.0, 20.0, 8000.0, -12000.0, 300.0]  # plate axes (z down): reads −20 N unloaded


def test_the_zero_frames_baseline_is_removed_before_forces_and_cop(tmp_path):
    """Frames 1-10 unloaded, an offset on every channel: with ZERO = [1, 10] the offsets are
    gone — no force while unloaded, the applied force and CoP while loaded; off, the offset
    stays and moves the CoP."""
    path = _plate_file(tmp_path / "z.c3d", zero=(1, 10), offset=OFFSET, unloaded=10)
    fixed = read_force_plates(path)
    assert fixed.zero_frames == (1, 10) and fixed.zero_note.startswith("applied: frames 1-10")
    np.testing.assert_allclose(fixed.forces_n[:100, 0], 0.0, atol=1e-9)
    np.testing.assert_allclose(fixed.forces_n[100:, 0], np.tile(GRF_N, (900, 1)), atol=1e-9)
    np.testing.assert_allclose(fixed.cop_m[100:, 0, :2], np.tile(COP_MM / 1000, (900, 1)),
                               atol=1e-12)
    raw = read_force_plates(path, remove_zero_offset=False)
    assert raw.zero_frames is None and raw.zero_note.startswith("off")
    np.testing.assert_allclose(raw.forces_n[:100, 0], np.tile(PLATE_TO_LAB @ OFFSET[:3], (100, 1)),
                               atol=1e-9)
    assert np.abs(raw.cop_m[100:, 0, :2] - COP_MM / 1000).max() > 5e-3  # > 5 mm off
    table, qc = plates_table("t", fixed, 1, 100, schema_defaults("force_plates"), None)
    assert qc["force_plate_zero"].startswith("applied") and not table["loaded"][:4].any()  # the 6 Hz filter spreads the step
    np.testing.assert_allclose(table["fz_n"][40:80], 700.0, atol=0.5)  # past the step ringing


@pytest.mark.parametrize("zero, why", [((0, 0), "no baseline"), ((1, 0), "no range"),
                                       ((1, 500), "beyond the file's 100 frames")])
def test_no_valid_zero_range_changes_nothing(tmp_path, zero, why):
    path = _plate_file(tmp_path / "z.c3d", zero=zero, offset=OFFSET, unloaded=10)
    plates = read_force_plates(path)
    assert plates.zero_frames is None and why in plates.zero_note
    np.testing.assert_allclose(plates.forces_n[:100, 0],
                               np.tile(PLATE_TO_LAB @ OFFSET[:3], (100, 1)), atol=1e-9)


def test_zero_range_from_frame_0_reads_as_from_frame_1(tmp_path):
    path = _plate_file(tmp_path / "z.c3d", zero=(0, 10), offset=OFFSET, unloaded=10)
    assert read_force_plates(path).zero_frames == (1, 10)


def test_an_unreadable_file_is_a_marker_error_naming_it(tmp_path):
    bad = tmp_path / "bad.c3d"
    bad.write_bytes(b"\0" * 1024)
    with pytest.raises(c3d_io.C3DReadError, match="bad.c3d"):
        read_trial(bad)


def test_the_methods_text_states_the_baseline_and_contact_choices():
    from stabmargin.config import validate_config
    from stabmargin.report.plates import force_plate_methods

    cfg = validate_config({})["force_plates"]
    text = force_plate_methods(cfg)
    assert "FORCE_PLATFORM:ZERO" in text and "was subtracted first" in text
    assert "the plate decided that foot's contact" in text
    off = force_plate_methods({**cfg, "remove_zero_offset": False, "contact_from_plates": False})
    assert "No baseline" in off and "from the markers only" in off


def test_a_type3_plate_goes_through_ezc3d_and_loses_its_baseline(tmp_path):
    """A Kistler-type plate (8 channels: fx12, fx34, fy14, fy23, fz1-fz4): ezc3d's module computes
    it on the same read; the ZERO baseline is removed from its forces (linear in the channels)."""
    n_frames, k = 100, 10
    load = np.array([10.0, 20.0, -5.0, -15.0, 150.0, 200.0, 180.0, 170.0])
    offset = np.array([1.0, -2.0, 3.0, 0.5, 4.0, -6.0, 2.0, 5.0])
    samples = np.tile(load[:, None], (1, n_frames * k))
    samples[:, :10 * k] = 0.0
    samples += offset[:, None]
    c3d = ezc3d.c3d()
    c3d["parameters"]["POINT"]["RATE"]["value"] = [100.0]
    c3d["parameters"]["POINT"]["LABELS"]["value"] = ["M"]
    c3d["parameters"]["POINT"]["UNITS"]["value"] = ["mm"]
    c3d["parameters"]["ANALOG"]["RATE"]["value"] = [100.0 * k]
    c3d["parameters"]["ANALOG"]["LABELS"]["value"] = [f"C{i}" for i in range(8)]
    c3d["parameters"]["ANALOG"]["UNITS"]["value"] = ["N"] * 8
    c3d["data"]["points"] = np.ones((4, 1, n_frames))
    c3d["data"]["analogs"] = samples[None]
    fp = c3d["parameters"]["FORCE_PLATFORM"]
    fp["USED"]["value"] = np.array([1])
    fp["TYPE"]["value"] = np.array([3])
    fp["ZERO"]["value"] = np.array([1, 10])
    fp["CHANNEL"]["value"] = np.arange(1, 9)[:, None]
    fp["CORNERS"]["value"] = np.array([[250, -250, 0], [-250, -250, 0], [-250, 250, 0],
                                       [250, 250, 0]], float).T[:, :, None]
    fp["ORIGIN"]["value"] = np.array([[120.0], [200.0], [45.0]])
    path = tmp_path / "t3.c3d"
    c3d.write(str(path))
    raw = read_force_plates(path, remove_zero_offset=False)
    ref = ezc3d.c3d(str(path), extract_forceplat_data=True)["data"]["platform"][0]
    np.testing.assert_allclose(raw.forces_n[:, 0], ref["force"].T, atol=1e-9)
    fixed = read_force_plates(path)
    assert fixed.zero_frames == (1, 10)
    np.testing.assert_allclose(fixed.forces_n[:100, 0], 0.0, atol=1e-9)
    # the plate's own axes are lab x, −y, −z (corners as above): F_z(lab) = −(sum of fz channels)
    np.testing.assert_allclose(fixed.forces_n[100:, 0, 2], -load[4:].sum(), atol=1e-9)
    np.testing.assert_allclose(fixed.forces_n[100:, 0, 0], load[0] + load[1], atol=1e-9)
