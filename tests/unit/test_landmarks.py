import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from stabmargin.markers import MarkerData
from stabmargin.kinematics.landmarks import (LandmarkResolver, MarkerSet, MarkerSetError,
                                             calibrate_clusters, harrington_hip_centres)

SET = MarkerSet(name="t", bos={}, landmarks={
    "knee_medial": {"cluster": {"markers": ["T1", "T2", "T3"], "calibration_marker": "KNM"}},
    "mid": {"midpoint": ["T1", "T2"]},
    "either": {"alternatives": [{"marker": "NOPE"}, {"mean": ["T1", "T2", "T3"]}]},
    "toward": {"offset": {"from": "T1", "toward": "T2", "distance_m": 0.01}},
})
LOCAL = np.array([[0.0, 0.0, 0.0], [0.12, 0.0, 0.0], [0.03, 0.09, 0.01], [0.05, -0.04, -0.2]])


def rigid_motion(n=50, seed=0):
    rng = np.random.default_rng(seed)
    rot = Rotation.from_rotvec(rng.normal(scale=0.5, size=(n, 3)))
    shift = rng.normal(size=(n, 3))
    return np.stack([rot.apply(p) + shift for p in LOCAL], axis=1)  # (n, 4, 3)


def test_a_cluster_fixed_point_follows_the_cluster_exactly():
    static = MarkerData(rigid_motion(20, 1), ["T1", "T2", "T3", "KNM"], 100.0, source="static.c3d")
    calibration = calibrate_clusters(SET, static)
    motion = rigid_motion(60, 2)
    trial = MarkerData(motion[:, :3], ["T1", "T2", "T3"], 100.0, source="walk.c3d")
    knee = LandmarkResolver(SET, trial, calibration)("knee_medial")
    np.testing.assert_allclose(knee, motion[:, 3], atol=1e-12)


def test_missing_calibration_is_named():
    trial = MarkerData(rigid_motion(5)[:, :3], ["T1", "T2", "T3"], 100.0, source="walk.c3d")
    with pytest.raises(MarkerSetError, match="walk.c3d.*knee_medial.*KNM"):
        LandmarkResolver(SET, trial)("knee_medial")


def test_midpoint_alternatives_and_offset():
    pts = rigid_motion(5)
    r = LandmarkResolver(SET, MarkerData(pts[:, :3], ["T1", "T2", "T3"], 100.0))
    np.testing.assert_allclose(r("mid"), 0.5 * (pts[:, 0] + pts[:, 1]))
    np.testing.assert_allclose(r("either"), pts[:, :3].mean(axis=1))
    np.testing.assert_allclose(np.linalg.norm(r("toward") - pts[:, 0], axis=1), 0.01)


def test_harrington_hip_centres_in_a_pelvis_frame():
    """Pelvis width 0.25 m, depth 0.16 m, axis-aligned: the regression's own numbers come back."""
    lasi, rasi = np.array([[0.0, 0.125, 1.0]]), np.array([[0.0, -0.125, 1.0]])
    lpsi, rpsi = np.array([[-0.16, 0.04, 1.0]]), np.array([[-0.16, -0.04, 1.0]])
    left, right = harrington_hip_centres(lasi, rasi, lpsi, rpsi)
    pw, pd = 250.0, 160.0
    expected_left = np.array([-0.24 * pd - 9.9, 0.33 * pw + 7.3, -0.30 * pw - 10.9]) / 1000 + [0, 0, 1.0]
    np.testing.assert_allclose(left[0], expected_left, atol=1e-12)
    np.testing.assert_allclose(right[0], expected_left * [1, -1, 1], atol=1e-12)
