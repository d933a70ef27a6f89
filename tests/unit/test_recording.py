"""Tests of the Rerun recordings: files verify, hold the expected entities, keep NaN out."""
from collections import defaultdict

import numpy as np
import pytest
import rerun as rr
from rerun.chunk import RrdReader

from stabmargin.viz.fsr import SIX_BODY_LINKS, write_fsr_recording
from stabmargin.stability.margins import bos_convex_hull
from stabmargin.viz.rerun_common import verify_rrd
from stabmargin.viz import trial as recording_trial
from stabmargin.viz.trial import write_trial_recording

N, RATE, FIRST = 120, 100.0, 7
LABELS = ["LHEE", "LTOE", "RHEE", "RTOE", "HEAD top"]  # a space needs escaping
GAP = slice(40, 52)  # frames where LHEE is missing
INF_FRAME = 60  # frame where LTOE is corrupt


def circle_markers():
    """Five markers on horizontal circles of different radius, height and phase; LHEE has a gap."""
    t = np.arange(N) / RATE
    r = np.array([0.10, 0.20, 0.15, 0.25, 0.05])
    z = np.array([0.05, 0.04, 0.05, 0.04, 1.70])
    phase = 2 * np.pi * t[:, None] + np.arange(5)[None, :] * 1.3
    m = np.stack([r * np.cos(phase), r * np.sin(phase), np.broadcast_to(z, phase.shape)], axis=-1)
    m[GAP, 0] = np.nan
    m[INF_FRAME, 1, 2] = np.inf  # a corrupt sample must be hidden like a missing one
    return m


def trial_kwargs():
    m = circle_markers()
    com = m[:, 4] - [0, 0, 0.8]
    mos = 0.05 + 0.01 * np.sin(np.arange(N) / 10)
    mos[10:15] = np.nan
    corners = np.array([[0.5, 0.4, 0], [-0.5, -0.4, 0], [0.5, -0.4, 0], [-0.5, 0.4, 0]])  # scrambled
    return dict(rate_hz=RATE, first_frame=FIRST, marker_labels=LABELS, markers_m=m,
                sticks={"trunk": (com, m[:, 4])},
                coms_m={"WFM": com, "HTP": com + 0.01}, xcom_m={"WFM": com + 0.02, "HTP": com},
                bos_outline_m=lambda mk: bos_convex_hull(mk[:, :4]),
                platform_m=np.broadcast_to(corners, (N, 4, 3)).copy(),
                mos_m={"WFM": mos, "HTP": mos + 0.01}, recording_id="trial-1")


def fsr_kwargs():
    t = np.linspace(0, 1, 50)
    sway = 0.05 * np.sin(2 * np.pi * t)
    pts = {"platform": np.zeros((50, 2)), "right_ankle": np.c_[-0.1 + 0 * t, 0.08 + 0 * t],
           "right_hip": np.c_[-0.1 + sway, 0.9 + 0 * t], "left_hip": np.c_[0.1 + sway, 0.9 + 0 * t],
           "left_ankle": np.c_[0.1 + 0 * t, 0.08 + 0 * t], "left_foot_sole": np.c_[0.1 + 0 * t, 0 * t],
           "trunk_top": np.c_[sway, 1.5 + 0 * t]}
    vel = np.gradient(sway, t)
    bx = np.r_[np.linspace(-0.2, 0.2, 20), np.nan, np.linspace(-0.2, 0.2, 20)]
    bv = np.r_[np.full(20, 0.5), np.nan, np.full(20, -0.5)]
    return dict(time_s=t, body_points_m=pts, com_m=np.c_[sway, 0.9 + 0 * t], cop_m=sway * 0.5,
                joint_torques_nm={"right_ankle": 10 * sway, "left_hip": -5 * sway},
                phase_path=(sway, vel), fsr_boundary=(bx, bv), label="S01 quiet FSR")


def read_rows(path):
    """{entity: {column: [values...]}} of the temporal rows of the file's recording store."""
    rows = defaultdict(lambda: defaultdict(list))
    for chunk in RrdReader(path).stream().to_chunks():
        if chunk.is_static:
            continue
        for col, values in chunk.to_record_batch().to_pydict().items():
            rows[chunk.entity_path][col].extend(values)
    return rows


def blueprint_views(path):
    """{(view class, origin)} of the blueprint stored in the file."""
    reader = RrdReader(path)
    (store,) = reader.blueprints()
    views = set()
    for chunk in reader.stream(store=store).to_chunks():
        d = chunk.to_record_batch().to_pydict()
        if "ViewBlueprint:class_identifier" in d:
            views.add((d["ViewBlueprint:class_identifier"][0][0], d["ViewBlueprint:space_origin"][0][0]))
    return views


def static_entities(path):
    return {c.entity_path for c in RrdReader(path).stream().to_chunks() if c.is_static}


@pytest.fixture(scope="module")
def trial_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("rec") / "trial.rrd"
    assert write_trial_recording(path, **trial_kwargs()) == path
    return path


@pytest.fixture(scope="module")
def fsr_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("rec") / "fsr.rrd"
    write_fsr_recording(path, **fsr_kwargs())
    return path


def test_trial_file_verifies_and_has_entities_and_blueprint(trial_file):
    verify_rrd(trial_file)
    assert not trial_file.with_suffix(".rrd.part").exists()
    rows = read_rows(trial_file)
    expected = {*(f"/world/markers/{rr.escape_entity_path_part(m)}" for m in LABELS),
                "/world/sticks/trunk", "/world/bos", "/world/platform", "/world/com/WFM", "/world/com/HTP", "/world/xcom/WFM",
                "/mos/WFM", "/mos/HTP"}
    assert expected <= set(rows)
    assert "/world/markers/LHEE" in static_entities(trial_file)  # the label, logged once
    assert [r.recording_id for r in RrdReader(trial_file).recordings()] == ["trial-1"]
    assert blueprint_views(trial_file) == {("3D", "world"), ("TimeSeries", "mos/WFM"),
                                           ("TimeSeries", "mos/HTP")}


def test_trial_timelines_are_c3d_frames_and_seconds(trial_file):
    rows = read_rows(trial_file)[r"/world/markers/HEAD\ top"]
    assert rows["frame"] == list(range(FIRST, FIRST + N))
    seconds = [d.total_seconds() for d in rows["time_s"]]
    np.testing.assert_allclose(seconds, np.arange(N) / RATE, atol=1e-6)


@pytest.mark.parametrize("j", [0, 1])
def test_missing_marker_samples_are_empty_not_zero(trial_file, j):
    rows = read_rows(trial_file)[f"/world/markers/{LABELS[j]}"]
    by_frame = dict(zip(rows["frame"], rows["Points3D:positions"]))
    truth = circle_markers()[:, j]
    assert len(by_frame) == N  # a row for every frame: missing ones must clear the point
    n_hidden = 0
    for i in range(N):
        got = by_frame[FIRST + i]
        if not np.isfinite(truth[i]).all():
            assert got == []
            n_hidden += 1
        else:
            np.testing.assert_allclose(got[0], truth[i], atol=1e-6)
    assert n_hidden == (12 if j == 0 else 1)


def test_mos_nan_samples_are_dropped(trial_file):
    rows = read_rows(trial_file)["/mos/WFM"]
    mos = trial_kwargs()["mos_m"]["WFM"]
    keep = np.flatnonzero(np.isfinite(mos))
    assert rows["frame"] == list(FIRST + keep)
    np.testing.assert_allclose([v[0] for v in rows["Scalars:scalars"]], mos[keep])


def test_bos_is_closed_hull_and_platform_a_rectangle(trial_file):
    rows = read_rows(trial_file)
    bos = np.array(rows["/world/bos"]["LineStrips3D:strips"][0][0])
    assert np.allclose(bos[0], bos[-1]) and len(bos) >= 4
    rect = np.array(rows["/world/platform"]["LineStrips3D:strips"][0][0])
    sides = np.linalg.norm(np.diff(rect, axis=0), axis=1)
    np.testing.assert_allclose(sorted(sides), [0.8, 0.8, 1.0, 1.0])  # no diagonal


def test_xcom_drawn_in_bos_plane(trial_file):
    rows = read_rows(trial_file)
    xcom = np.array([p[0] for p in rows["/world/xcom/WFM"]["Points3D:positions"]])
    bos = np.array(rows["/world/bos"]["LineStrips3D:strips"][0][0])
    assert xcom[0, 2] == pytest.approx(bos[:-1, 2].mean(), abs=1e-6)


def test_fsr_file_verifies_and_has_entities(fsr_file):
    verify_rrd(fsr_file)
    rows = read_rows(fsr_file)
    links = {f"/model/links/{a}-{b}" for a, b in SIX_BODY_LINKS}
    expected = links | {"/model/com", "/model/cop", "/model/points/trunk_top",
                        "/torques/right_ankle", "/torques/left_hip", "/phase/plane/state",
                        "/phase/series/position", "/phase/series/velocity"}
    assert expected <= set(rows)
    assert {"/phase/plane/fsr_boundary", "/phase/plane/path"} <= static_entities(fsr_file)
    assert blueprint_views(fsr_file) == {("3D", "model"), ("3D", "phase/plane"),
                                         ("TimeSeries", "torques"), ("TimeSeries", "phase/series")}
    state = np.array([p[0] for p in rows["/phase/plane/state"]["Points3D:positions"]])
    assert np.allclose(state[:, 0], 0.0)  # frontal plane drawn at x = 0


def test_fsr_boundary_split_at_nan(fsr_file):
    for chunk in RrdReader(fsr_file).stream().to_chunks():
        if chunk.entity_path == "/phase/plane/fsr_boundary":
            strips = chunk.to_record_batch().to_pydict()["LineStrips3D:strips"][0]
            assert [len(s) for s in strips] == [20, 20]
            assert not np.isnan(np.array(strips[0] + strips[1])).any()
            return
    pytest.fail("no FSR boundary in file")


def test_failure_mid_write_leaves_no_file_and_keeps_old(tmp_path, monkeypatch):
    path = tmp_path / "trial.rrd"
    path.write_bytes(b"previous good file")

    def boom(*args, **kwargs):
        assert path.with_suffix(".rrd.part").stat().st_size > 0  # really mid-write
        raise RuntimeError("disk full")

    monkeypatch.setattr(recording_trial, "send_scalars", boom)  # after markers were written
    with pytest.raises(RuntimeError, match="disk full"):
        write_trial_recording(path, **trial_kwargs())
    assert path.read_bytes() == b"previous good file"
    assert list(tmp_path.iterdir()) == [path]


def test_bad_shape_raises_before_writing(tmp_path):
    kw = trial_kwargs()
    kw["mos_m"] = {"WFM": np.zeros(N - 1)}
    with pytest.raises(ValueError, match="mos_m"):
        write_trial_recording(tmp_path / "t.rrd", **kw)
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("change", [{"marker_labels": ["A", "A", "B", "C", "D"]}, {"rate_hz": 0.0}])
def test_bad_labels_or_rate_raise(tmp_path, change):
    with pytest.raises(ValueError):
        write_trial_recording(tmp_path / "t.rrd", **{**trial_kwargs(), **change})
    assert list(tmp_path.iterdir()) == []


def test_unknown_link_raises(tmp_path):
    with pytest.raises(ValueError, match="trunk_top"):
        write_fsr_recording(tmp_path / "f.rrd", **{**fsr_kwargs(), "body_points_m": {
            k: v for k, v in fsr_kwargs()["body_points_m"].items() if k != "trunk_top"}})


def test_verify_rrd_rejects_garbage(tmp_path):
    bad = tmp_path / "bad.rrd"
    bad.write_bytes(b"not an rrd file at all")
    with pytest.raises(RuntimeError, match="verify failed"):
        verify_rrd(bad)


def test_convex_hull_ignores_interior_and_nan():
    square = np.array([[0, 0, 0.1], [1, 0, 0.1], [1, 1, 0.1], [0, 1, 0.1],
                       [0.5, 0.5, 0.1], [np.nan] * 3], float)[None]
    hull = bos_convex_hull(square)[0]
    v = hull[~np.isnan(hull).any(axis=1)]
    assert len(v) == 4 and {tuple(p[:2]) for p in v} == {(0, 0), (1, 0), (1, 1), (0, 1)}
    area = 0.5 * np.sum(v[:, 0] * np.roll(v[:, 1], -1) - np.roll(v[:, 0], -1) * v[:, 1])
    assert area == pytest.approx(1.0)  # counter-clockwise, positive
    assert np.isnan(bos_convex_hull(square[:, :2])).all()  # < 3 points: no BoS


def test_optional_parts_may_be_absent(tmp_path):
    kw = {**trial_kwargs(), "platform_m": None, "mos_m": {}, "sticks": {}, "xcom_m": {}}
    path = write_trial_recording(tmp_path / "bare.rrd", **kw)
    verify_rrd(path)
    entities = set(read_rows(path))
    assert "/world/platform" not in entities and not any(e.startswith("/mos") for e in entities)
    assert blueprint_views(path) == {("3D", "world")}


def test_xi_recording_moves_the_boundary_with_the_platform_time(tmp_path):
    """The ξ(t) recording: the state moves, the boundary drawn at each frame is the surface at
    that frame's platform time (two instants with different boundaries: the strips differ)."""
    import pandas as pd

    from stabmargin.fsr.continuous import BoundarySurface
    from stabmargin.viz.xi import record_xi

    points = pd.DataFrame([{"platform_time_s": t, "cbar": c, "boundary_m": -0.1 - c - t,
                            "success": True} for t in (0.0, 0.6) for c in (0.0, 0.5, 1.0)])
    surface = BoundarySurface(points, 0.05)
    n = 40
    series = pd.DataFrame({"participant": "P01", "trial": "left_large_1", "strategy": "fBoS",
                           "frame": np.arange(n) + 100, "time_s": np.arange(n) / 50,
                           "platform_time_s": np.linspace(0, 0.6, n),
                           "c_bar": np.linspace(0.5, 0.3, n), "l_b_m": 0.3,
                           "xcom_velocity_m": -0.1, "xi_cm": np.linspace(5, -2, n)})
    index = record_xi(series, surface, 0.44, tmp_path)
    path = tmp_path / index[0]["file"]
    verify_rrd(path)
    rows = read_rows(path)
    assert {"/phase/state", "/phase/boundary", "/xi/xi_cm", "/platform/time_s"} <= set(rows)
    strips = rows["/phase/boundary"]["LineStrips3D:strips"]
    first, last = np.array(strips[0][0]), np.array(strips[-1][0])
    # z = boundary in BoS widths of the model: -(0.1 + c̄ + t) / 0.44 at t = 0 and t = 0.6
    np.testing.assert_allclose(first[:, 2], -(0.1 + first[:, 1]) / 0.44, atol=1e-6)
    np.testing.assert_allclose(last[:, 2], -(0.7 + last[:, 1]) / 0.44, atol=1e-6)
