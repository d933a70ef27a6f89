"""Plug-in Gait joint-centre functions against analytic properties and pyCGM's published example;
the marker set's ``plugin_gait`` landmarks name the markers they need."""
import numpy as np
import pytest

from stabmargin.kinematics.landmarks import MarkerSet
from stabmargin.kinematics.plugin_gait import (chord_joint_centre, davis_hip_centres,
                                               pelvis_frame, point_markers)


def test_the_chord_point_is_at_delta_from_the_marker_at_a_right_angle_in_the_plane():
    rng = np.random.default_rng(19)
    a, b, c = (rng.normal(size=(50, 3)) for _ in range(3))
    b += 3.0  # the proximal centre far enough from the marker for a chord of 0.3
    j = chord_joint_centre(a, b, c, 0.3)
    np.testing.assert_allclose(np.linalg.norm(j - c, axis=1), 0.3, atol=1e-12)
    np.testing.assert_allclose(np.sum((b - j) * (c - j), axis=1), 0.0, atol=1e-12)
    normal = np.cross(a - c, b - c)
    np.testing.assert_allclose(np.sum((j - c) * normal, axis=1), 0.0, atol=1e-10)


def test_davis_hip_centres_reproduce_pycgms_published_example():
    """pyCGM's ``hipJointCenter`` doctest (mm, marker radius 7 mm): MeanLegLength 940,
    ASIS-trochanter 72.512 both sides, InterAsisDistance 215.908996582031, the pelvis frame as
    origin and unit-axis end points; left [182.57097799, 339.43231799, 935.52900136], right
    [308.38050352, 322.80342433, 937.98979092]."""
    origin = np.array([[251.60830688, 391.74131775, 1032.89349365]])
    ends = np.array([[251.74063624, 392.72694721, 1032.78850073],
                     [250.61711554, 391.87232862, 1032.8741063],
                     [251.60295336, 391.84795134, 1033.88777762]])
    axes = (ends - origin).T[None]  # columns x, y, z
    hips = davis_hip_centres(origin / 1000, axes, 0.940, 0.215908996582031,
                             {"left": 0.072512, "right": 0.072512}, 0.007)
    np.testing.assert_allclose(1000 * hips["left"][0], [182.57097799, 339.43231799, 935.52900136],
                               atol=1e-3)
    np.testing.assert_allclose(1000 * hips["right"][0], [308.38050352, 322.80342433, 937.98979092],
                               atol=1e-3)


def test_a_symmetric_pelvis_has_mirror_image_hip_centres():
    lasi, rasi = np.array([[0.1, 0.12, 1.0]]), np.array([[0.1, -0.12, 1.0]])
    lpsi, rpsi = np.array([[-0.06, 0.04, 1.03]]), np.array([[-0.06, -0.04, 1.03]])
    origin, axes = pelvis_frame(lasi, rasi, lpsi, rpsi)
    np.testing.assert_allclose(axes[0].T @ axes[0], np.eye(3), atol=1e-12)  # orthonormal,
    assert np.linalg.det(axes[0]) == pytest.approx(1.0)                      # right-handed
    hips = davis_hip_centres(origin, axes, 0.9, 0.24, {"left": 0.07, "right": 0.07}, 0.007)
    np.testing.assert_allclose(hips["left"] * [1, -1, 1], hips["right"], atol=1e-12)
    assert hips["left"][0, 0] < 0.1 and hips["left"][0, 2] < 1.0  # behind and below the ASIS


def test_plugin_gait_landmarks_name_the_markers_they_need(root):
    ms = MarkerSet.from_yaml(root / "config/markersets/plugin_gait.yaml")
    used = ms.referenced_markers()
    assert {"LTHI", "RTIB", "LFIN", "RWRA"} <= set(used)
    assert not {"knee_left", "hip_mid", "thorax_com"} & set(used)  # point names, not markers
    assert point_markers("ankle_left") == ["LASI", "RASI", "LPSI", "RPSI", "LTHI", "LKNE", "LTIB",
                                           "LANK"]
    labels = [m for m in used if m != "LTIB"]
    missing = ms.unresolved(labels)
    assert missing["pig_ankle_left"] == ["LTIB"] and "pig_ankle_right" not in missing
    for bad in ("elbow_middle", "knee", "pelvis"):
        with pytest.raises(KeyError):
            point_markers(bad)
