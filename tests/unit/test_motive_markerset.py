"""The bundled Motive "Conventional Full Body (39)" marker set with medial markers (issue 18),
on a licensed real Plug-in Gait walk (BTKData, BSD-3) rewritten as a Motive export: only the 39
Plug-in Gait labels, a ``Name:`` prefix, and medial elbow/knee/ankle markers placed on the line
between the two lateral markers."""
import numpy as np
import pytest

from stabmargin.cli import main
from stabmargin.io.c3d import read_c3d, write_c3d
from stabmargin.kinematics.landmarks import LandmarkResolver, MarkerSet

WALK = "data/real/btk-pig/PiG_Motion-FlatFoot-Full.c3d"
PIG39 = ["LFHD", "RFHD", "LBHD", "RBHD", "C7", "T10", "CLAV", "STRN", "RBAK", "LASI", "RASI",
         "LPSI", "RPSI"] + [s + m for s in "LR" for m in
                            ("SHO", "UPA", "ELB", "FRM", "WRA", "WRB", "FIN",
                             "THI", "KNE", "TIB", "ANK", "HEE", "TOE")]
#: medial marker -> (lateral marker, the other side's lateral marker, distance medial (m)):
#: twice Plug-in Gait's half joint widths, so the midpoints are Plug-in Gait's joint centres
MEDIAL = {"LShin_3": ("LKNE", "RKNE", 0.10), "RShin_3": ("RKNE", "LKNE", 0.10),
          "LFoot_3": ("LANK", "RANK", 0.07), "RFoot_3": ("RANK", "LANK", 0.07),
          "LUArm_3": ("LELB", "RELB", 0.07), "RUArm_3": ("RELB", "LELB", 0.07)}


def _motive_copy(root, path, medial=True):
    d = read_c3d(root / WALK)
    labels = [m for m in PIG39 if d.has(m)]
    points = [d.marker(m) for m in labels]
    if medial:
        for name, (lateral, other, dist) in MEDIAL.items():
            a, b = d.marker(lateral), d.marker(other)
            unit = (b - a) / np.linalg.norm(b - a, axis=1, keepdims=True)
            points.append(a + dist * unit)
            labels.append(name)
    write_c3d(path, np.stack(points, axis=1), [f"Skeleton_001:{m}" for m in labels], d.rate_hz,
              first_frame=d.first_frame)
    return path


@pytest.fixture(scope="module")
def sets(root):
    return {name: MarkerSet.from_yaml(root / f"config/markersets/{name}.yaml")
            for name in ("motive_conventional", "plugin_gait")}


def test_the_39_labels_are_plug_in_gaits_and_every_marker_is_one_of_them_or_medial(sets):
    assert len(PIG39) == 39
    referenced = set(sets["motive_conventional"].referenced_markers())
    assert referenced <= set(PIG39) | set(MEDIAL), referenced - set(PIG39) - set(MEDIAL)


@pytest.mark.parametrize("medial", [True, False])
def test_a_motive_export_resolves_every_landmark(root, tmp_path, capsys, sets, medial):
    path = _motive_copy(root, tmp_path / "motive.c3d", medial)
    ms = sets["motive_conventional"]
    assert main(["inspect", str(path), "--markerset",
                 str(root / "config/markersets/motive_conventional.yaml")]) == 0
    out = capsys.readouterr().out
    assert f"marker set 'motive_conventional': {len(ms.landmarks)} of {len(ms.landmarks)} " \
           "landmarks resolve" in out and "MISSING" not in out, out
    data = read_c3d(path, markers=ms.referenced_markers())
    motive = LandmarkResolver(ms, data)
    pig = LandmarkResolver(sets["plugin_gait"], read_c3d(root / WALK))
    for name in ms.landmarks:  # computed (markers missing in a few frames of the walk aside)
        assert np.isfinite(motive(name)).all(axis=1).mean() > 0.8, name
    # the medial markers on the lateral markers' line at twice Plug-in Gait's half widths: the
    # midpoint joint centres are Plug-in Gait's; without them, the fallbacks are Plug-in Gait's
    for name in ("knee_left", "knee_right", "ankle_left", "ankle_right", "elbow_left",
                 "elbow_right", "hip_left", "head_centre"):
        mine, theirs = motive(name), pig(name)
        both = np.isfinite(mine).all(axis=1) & np.isfinite(theirs).all(axis=1)
        assert both.mean() > 0.8, name
        np.testing.assert_allclose(mine[both], theirs[both], atol=1e-6, err_msg=name)


def test_medial_markers_change_the_knee_centre_when_the_knee_is_wider(root, tmp_path, sets):
    """A knee 14 cm wide (medial marker 14 cm in): the centre is 7 cm medial, not Plug-in Gait's
    assumed 5 cm — the medial marker is used, not the fallback."""
    d = read_c3d(root / WALK)
    a, b = d.marker("LKNE"), d.marker("RKNE")
    unit = (b - a) / np.linalg.norm(b - a, axis=1, keepdims=True)
    labels = [m for m in PIG39 if d.has(m)] + ["LShin_3"]
    points = np.stack([d.marker(m) for m in labels[:-1]] + [a + 0.14 * unit], axis=1)
    write_c3d(tmp_path / "wide.c3d", points, labels, d.rate_hz, first_frame=d.first_frame)
    ms = sets["motive_conventional"]
    knee = LandmarkResolver(ms, read_c3d(tmp_path / "wide.c3d", markers=ms.referenced_markers()))(
        "knee_left")
    dist = np.linalg.norm(knee - a, axis=1)
    np.testing.assert_allclose(dist[np.isfinite(dist)], 0.07, atol=1e-6)
