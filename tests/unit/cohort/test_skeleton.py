"""Markers sit on the skeleton so that the thesis marker set returns its joint centres."""
import numpy as np

from stabmargin.cohort.body import Body
from stabmargin.config import CHECKOUT as ROOT
from stabmargin.cohort.skeleton import compose, knee_by_ik, neutral_pose
from stabmargin.markers import MarkerData
from stabmargin.kinematics.landmarks import LandmarkResolver, MarkerSet, calibrate_clusters

MARKERSET = MarkerSet.from_yaml(ROOT / "config" / "markersets" / "thesis.yaml")


def _data(markers):
    labels = sorted(markers)
    return MarkerData(np.stack([markers[m] for m in labels], axis=1), labels, 100.0)


def test_noise_free_markers_recover_the_joint_centres():
    body = Body(1.80, 80.0, 0.24)
    n = 50
    static_lms, static_pts = compose(body, neutral_pose(body, n), np.zeros((n, 2)), static=True)
    calibration = calibrate_clusters(MARKERSET, _data(static_pts))
    pose = neutral_pose(body, n)
    t = np.linspace(0, 1, n)
    pose.theta_leg, pose.theta_hat = 0.05 * np.sin(6 * t), 0.15 * np.sin(4 * t)
    pose.phi_trunk = 0.1 * np.sin(5 * t)
    pose.arm_flex = {"left": 0.4 * t, "right": -0.3 * t}
    lms, pts = compose(body, pose, np.stack([0.1 * t, -0.05 * t], 1))
    resolver = LandmarkResolver(MARKERSET, _data(pts), calibration)
    for name in ("head_centre", "neck", "thorax_low", "pelvis_centre", "hip_left", "hip_right",
                 "elbow_left", "wrist_right", "knee_left", "knee_right", "shoulder_left"):
        np.testing.assert_allclose(resolver(name), lms[name], atol=1e-9, err_msg=name)
    # ankles: the medial malleolus is reconstructed from the foot cluster, which does not
    # follow the shank's roll; the error stays sub-millimetre for these angles
    for side in ("left", "right"):
        assert np.abs(resolver(f"ankle_{side}") - lms[f"ankle_{side}"]).max() < 1e-3


def test_knee_ik_keeps_segment_lengths_and_flexes_forward():
    hip = np.array([[0.0, 0.0, 0.9], [0.0, 0.0, 0.85]])
    ankle = np.array([[0.0, 0.0, 0.07], [0.0, 0.0, 0.07]])
    knee = knee_by_ik(hip, ankle, 0.42, 0.41)
    np.testing.assert_allclose(np.linalg.norm(hip - knee, axis=1), 0.42, atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(knee - ankle, axis=1), 0.41, atol=1e-12)
    assert knee[1, 0] > 0.05 and abs(knee[0, 0]) < 1e-3
