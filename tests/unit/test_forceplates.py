"""Force plates (issue 19): reading through ezc3d in SI and the lab frame, filtering and
resampling to the marker frames, the moving plate's inertia, the CoP threshold, and the
``forceplates`` table and QC columns of ``process``."""
import ezc3d
import numpy as np
import pandas as pd
import pytest

from helpers.plates import one_plate_c3d
from stabmargin.config import load_config, schema_defaults
from stabmargin.io.c3d import read_c3d, write_c3d
from stabmargin.io.forceplates import read_force_plates
from stabmargin.io.sheets import participant_sheets
from stabmargin.kinematics.forceplates import PlateSettings, centre_of_pressure, plate_series
from stabmargin.pipeline.forceplates import COLUMNS, plates_table
from stabmargin.pipeline.participant import process_participant

PIG_WITH_PLATES = ["btk-pig/PiG_Motion-FlatFoot-Full.c3d", "btk-pig/PiG_Calibration-FlatFoot-Full.c3d",
                   "pycgm/Movement_trial.c3d", "pycgm/Static_trial.c3d"]
SETTINGS = PlateSettings(cutoff_hz=6.0, filter_order=4, cop_threshold_n=20.0, moving=False,
                         top_mass_kg=0.0, top_com_depth_m=0.0)

# The synthetic plate: surface centre (1.0, 0.5, 0) m, 0.5 m square, its own axes x = lab x,
# y = −lab y, z = −lab z (AMTI: z down), transducer origin 40 mm below the surface.
CENTRE_MM = np.array([1000.0, 500.0, 0.0])
PLATE_TO_LAB = np.diag([1.0, -1.0, -1.0])
ORIGIN_MM = np.array([0.0, 0.0, -40.0])        # surface centre -> transducer, plate axes
GRF_N = np.array([30.0, -20.0, 700.0])          # lab frame
COP_OFFSET_MM = np.array([60.0, -30.0, 0.0])    # lab frame, from the surface centre
FREE_MOMENT_NMM = 5000.0                        # about the vertical: must not move the CoP


def _synthetic_plate(path, grf_n=GRF_N, n_frames=200, k=10):
    """A C3D with one marker and one type-2 plate whose six channels (N, N·mm, plate axes,
    moments about the transducer) encode ``grf_n`` applied at CENTRE + COP_OFFSET."""
    force_p = PLATE_TO_LAB.T @ grf_n
    r_p = PLATE_TO_LAB.T @ COP_OFFSET_MM
    moment_centre_p = np.cross(r_p, force_p) + PLATE_TO_LAB.T @ [0, 0, FREE_MOMENT_NMM]
    # moment about the transducer from the moment about the surface centre: M_o = M_c + o × F
    moment_origin_p = moment_centre_p + np.cross(ORIGIN_MM, force_p)
    points = np.ones((4, 1, n_frames))
    points[:3] = 100.0
    channels = np.concatenate([force_p, moment_origin_p])
    corners = CENTRE_MM + np.array([[250, -250, 0], [-250, -250, 0], [-250, 250, 0],
                                    [250, 250, 0]], float)
    # ORIGIN stored as files usually do, z > 0
    c3d = one_plate_c3d(np.tile(channels[:, None], (1, n_frames * k)), points, 2, corners,
                        -ORIGIN_MM)
    c3d.write(str(path))
    return path


def test_a_synthetic_type2_plate_gives_its_force_and_cop(tmp_path):
    path = _synthetic_plate(tmp_path / "plate.c3d")
    plates = read_force_plates(path)
    assert plates.n_plates == 1 and plates.types == [2] and plates.samples_per_frame == 10
    np.testing.assert_allclose(plates.forces_n[:, 0], np.tile(GRF_N, (2000, 1)), atol=1e-4)
    np.testing.assert_allclose(plates.centre_m[0], CENTRE_MM / 1000)
    table, qc = plates_table("t", plates, 1, 200, _section(), None)
    assert qc == {"force_plates": 1, "force_plate_loaded_frames": 200,
                  "force_plate_zero": "not applied: ZERO = [1, 0] is no range"}
    assert table["loaded"].all()
    np.testing.assert_allclose(table[["fx_n", "fy_n", "fz_n"]], np.tile(GRF_N, (200, 1)), atol=1e-3)
    expected = (CENTRE_MM + COP_OFFSET_MM) / 1000
    np.testing.assert_allclose(table[["cop_x_m", "cop_y_m", "cop_z_m"]],
                               np.tile(expected, (200, 1)), atol=1e-6)
    # the moment about the surface centre (N·m): r × F plus the free moment, lab frame
    moment = np.cross(COP_OFFSET_MM / 1000, GRF_N) + [0, 0, FREE_MOMENT_NMM / 1000]
    np.testing.assert_allclose(table[["mx_nm", "my_nm", "mz_nm"]], np.tile(moment, (200, 1)),
                               atol=1e-3)


def test_the_axis_map_rotates_forces_and_cop_as_it_rotates_markers(tmp_path):
    path = _synthetic_plate(tmp_path / "plate.c3d")
    axis_map = {"x": "+y", "y": "-x", "z": "+z"}
    rot = read_force_plates(path, axis_map)
    markers = read_c3d(path, axis_map)
    np.testing.assert_allclose(rot.forces_n[0, 0], [GRF_N[1], -GRF_N[0], GRF_N[2]], atol=1e-4)
    np.testing.assert_allclose(rot.cop_m[0, 0], [0.47, -1.06, 0.0], atol=1e-6)
    np.testing.assert_allclose(markers.points_m[0, 0], [0.1, -0.1, 0.1])


def test_below_the_threshold_the_cop_is_undefined(tmp_path):
    path = _synthetic_plate(tmp_path / "light.c3d", grf_n=np.array([1.0, 0.0, 15.0]))
    table, qc = plates_table("t", read_force_plates(path), 1, 200, _section(), None)
    assert qc["force_plate_loaded_frames"] == 0 and not table["loaded"].any()
    assert table[["cop_x_m", "cop_y_m", "cop_z_m"]].isna().all().all()
    assert np.allclose(table["fz_n"], 15.0)   # the force itself is kept


def test_resampling_keeps_the_frame_times_and_refuses_aliasing():
    k, n_frames, analog_hz = 10, 300, 1000.0
    t = np.arange(n_frames * k) / analog_hz
    forces = np.zeros((t.size, 1, 3))
    forces[:, 0, 2] = 700.0 + 100.0 * np.sin(2 * np.pi * 1.0 * t)
    out = plate_series(forces, np.zeros_like(forces), np.zeros((1, 3)), analog_hz, k, SETTINGS)
    frame_t = np.arange(n_frames) / 100.0
    inner = slice(50, -50)
    # the first sample of each frame: no lag (averaging the frame's samples would lag by
    # 4.5 ms, an error of 2.8 N on this 100 N, 1 Hz sine); the filter's gain at 1 Hz is 0.9992
    np.testing.assert_allclose(out["force_n"][inner, 0, 2],
                               700.0 + 100.0 * np.sin(2 * np.pi * frame_t[inner]), atol=0.3)
    with pytest.raises(ValueError, match="alias"):
        plate_series(forces, np.zeros_like(forces), np.zeros((1, 3)), analog_hz, k,
                     PlateSettings(50.0, 4, 20.0, False, 0.0, 0.0))


def test_a_moving_plate_loses_its_top_inertia_and_moves_its_centre():
    """A person standing still at the centre of a plate on a platform accelerating at 2 m/s²
    along x. The transducers also push the plate's 20 kg top, whose centre of mass is 5 cm
    below the surface: they read 40 N more along x and, about the surface centre,
    (0, 0, −0.05) × (40, 0, 0) = (0, −2, 0) N·m. Corrected: 700 N straight up at the centre,
    which moves with the platform."""
    k, n_frames, rate = 10, 200, 100.0
    accel, mass, depth = 2.0, 20.0, 0.05
    t = np.arange(n_frames) / rate
    platform = np.zeros((n_frames, 3))
    platform[:, 0] = 0.5 * accel * t ** 2
    forces = np.zeros((n_frames * k, 1, 3))
    forces[:, 0] = [mass * accel, 0.0, 700.0]
    moments = np.zeros_like(forces)
    moments[:, 0, 1] = -depth * mass * accel
    moving = PlateSettings(6.0, 4, 20.0, True, mass, depth)
    out = plate_series(forces, moments, np.zeros((1, 3)), rate * k, k, moving, platform)
    inner = slice(5, -5)
    np.testing.assert_allclose(out["force_n"][inner, 0], np.tile([0, 0, 700.0], (190, 1)),
                               atol=1e-6)
    np.testing.assert_allclose(out["moment_nm"][inner, 0], 0.0, atol=1e-6)
    np.testing.assert_allclose(out["cop_m"][inner, 0, :2], platform[inner, :2], atol=1e-6)
    fixed = plate_series(forces, moments, np.zeros((1, 3)), rate * k, k, SETTINGS)
    assert np.allclose(fixed["force_n"][inner, 0, 0], mass * accel)  # off: nothing subtracted
    assert np.allclose(fixed["cop_m"][inner, 0, 0], depth * mass * accel / 700.0)


def _raw_type2_cop(path):
    """CoP (n, n_plates, 3, m, file axes) from the raw analog channels of type-2 plates, with the
    textbook formula about the transducer origin, independent of ezc3d's platform module:
    in plate axes x = (−My + oz·Fx) / Fz, y = (Mx + oz·Fy) / Fz, o the surface centre ->
    transducer vector, then rotated by the plate axes the corners define."""
    c3d = ezc3d.c3d(str(path))
    fp = c3d["parameters"]["FORCE_PLATFORM"]
    analogs = c3d["data"]["analogs"][0]
    channels = np.asarray(fp["CHANNEL"]["value"]).reshape(6, -1, order="A")
    corners = np.asarray(fp["CORNERS"]["value"], float).reshape(3, 4, -1)
    origins = np.asarray(fp["ORIGIN"]["value"], float).reshape(3, -1)
    out = []
    for p in range(channels.shape[1]):
        fx, fy, fz, mx, my, _ = (analogs[c - 1] for c in channels[:, p])
        oz = -abs(origins[2, p])                      # the surface lies above the transducer
        with np.errstate(divide="ignore", invalid="ignore"):
            local = np.stack([(-my + oz * fx) / fz, (mx + oz * fy) / fz, np.zeros_like(fz)])
        c = corners[:, :, p]
        ax = (c[:, 0] - c[:, 1]) / np.linalg.norm(c[:, 0] - c[:, 1])
        ay = c[:, 0] - c[:, 3]
        az = np.cross(ax, ay) / np.linalg.norm(np.cross(ax, ay))
        frame = np.stack([ax, np.cross(az, ax), az], axis=1)
        out.append((frame @ local).T + c.mean(axis=1))
    return np.stack(out, axis=1) / 1000.0


#: ezc3d's CoP against the raw-channel formula (m), where Fz ≥ 20 N; measured: < 1e-12 m
COP_TOLERANCE_M = 1e-6


@pytest.mark.parametrize("name", PIG_WITH_PLATES)
def test_ezc3d_cop_matches_the_cop_from_forces_and_moments(root, name):
    path = root / "data/real" / name
    plates = read_force_plates(path)
    raw = _raw_type2_cop(path)
    loaded = plates.forces_n[..., 2] >= 20.0
    assert loaded.any(axis=0).sum() >= 2, "the test needs loaded plates"
    err = np.abs(plates.cop_m - raw)[loaded]
    assert err.max() < COP_TOLERANCE_M, f"{name}: ezc3d's CoP differs by {err.max():.3g} m"
    # and the CoP this package computes from the moments it read (N·m about the surface centre)
    ours, _ = centre_of_pressure(plates.forces_n, plates.moments_nm, plates.centre_m, 20.0)
    err = np.abs(ours - raw)[loaded]
    assert err.max() < COP_TOLERANCE_M, f"{name}: our CoP differs by {err.max():.3g} m"


def _section():
    return schema_defaults("force_plates")


def test_process_writes_plate_rows_only_for_trials_with_plates(root, tmp_path, monkeypatch):
    """The real BTK walk (two plates) beside the same markers rewritten without plates."""
    monkeypatch.chdir(root)  # the configuration's paths are relative to the checkout
    cfg = load_config(root / "config/config.plugin_gait.yaml")
    person, trials = participant_sheets(cfg["dataset"], "BTK01")
    walk = read_c3d(trials.set_index("trial").loc["walk", "path"])
    write_c3d(tmp_path / "bare.c3d", walk.points_m, walk.labels, walk.rate_hz,
              first_frame=walk.first_frame)
    bare = trials[trials["trial"] == "walk"].assign(trial="bare", path=str(tmp_path / "bare.c3d"))
    tables = process_participant(cfg, person, pd.concat([trials, bare], ignore_index=True))
    qc = tables["qc"].set_index("trial")
    fp = tables["forceplates"]
    assert qc.loc["walk", "force_plates"] == 2 and qc.loc["bare", "force_plates"] == 0
    assert qc.loc["bare", "force_plate_loaded_frames"] == 0
    assert 0 < qc.loc["walk", "force_plate_loaded_frames"] < walk.n_frames
    assert set(fp["trial"]) == {"walk"} and len(fp) == 2 * walk.n_frames
    assert list(fp.columns) == ["trial", "frame", "plate", *COLUMNS, "loaded", "participant"]
    assert fp["frame"].min() == walk.first_frame
    loaded = fp[fp["loaded"]]
    assert loaded["cop_x_m"].notna().all() and fp.loc[~fp["loaded"], "cop_x_m"].isna().all()
    # a loaded plate's CoP lies on the plate (0.5 m squares at z = 0)
    plates = read_force_plates(trials.set_index("trial").loc["walk", "path"])
    for p, rows in loaded.groupby("plate"):
        low, high = plates.corners_m[p - 1].min(axis=0), plates.corners_m[p - 1].max(axis=0)
        inside = rows[["cop_x_m", "cop_y_m"]].to_numpy()
        assert ((inside >= low[:2] - 0.01) & (inside <= high[:2] + 0.01)).all()


def test_the_methods_text_states_the_force_plate_settings(root):
    from stabmargin.config import validate_config
    from stabmargin.kinematics.segments import SegmentModel
    from stabmargin.report.methods import methods_text

    model = SegmentModel.from_yaml(root / "config/segment_models/winter_variants.yaml")
    cfg = validate_config({"force_plates": {"cutoff_hz": 8.0, "cop_threshold_n": 30.0}})
    text = " ".join(methods_text(cfg, model))
    assert "at 8 Hz at the analog rate" in text and "below 30 N" in text
    assert "fixed to the lab floor" in text
    cfg["force_plates"].update(move_with_platform=True, top_mass_kg=12.5)
    assert "inertia of their top (12.5 kg" in " ".join(methods_text(cfg, model))
