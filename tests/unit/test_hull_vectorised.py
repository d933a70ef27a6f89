"""The all-frames convex hull of the BoS against scipy's Qhull frame by frame (issue 19's bench:
the per-frame Qhull call was the largest cost of a trial after the read)."""
import numpy as np
import pytest
from scipy.spatial import ConvexHull

from stabmargin.stability.margins import bos_convex_hull


def _qhull(frame):
    """Hull vertices (m, 3) of one frame by Qhull, counter-clockwise from the smallest (x, y)."""
    pts = frame[np.isfinite(frame).all(axis=1)]
    if len(pts) < 3:
        return np.zeros((0, 3))
    idx = ConvexHull(pts[:, :2]).vertices
    first = np.lexsort((pts[:, 1], pts[:, 0]))[0]
    return pts[np.roll(idx, -int(np.flatnonzero(idx == first)[0]))]


@pytest.mark.parametrize("p", [3, 4, 6, 8])
def test_every_frame_matches_qhull(p):
    rng = np.random.default_rng(p)
    pts = rng.uniform(-0.3, 0.3, size=(2000, p, 3))
    pts[rng.uniform(size=(2000, p)) < 0.2] = np.nan           # unseen markers, feet lifted
    hull = bos_convex_hull(pts)
    for f in range(len(pts)):
        want = _qhull(pts[f])
        got = hull[f][np.isfinite(hull[f]).all(axis=1)]
        assert got.shape == want.shape and np.array_equal(got, want), f"frame {f}"
        assert np.isnan(hull[f, len(want):]).all()


def test_degenerate_frames_collinear_repeated_and_too_few():
    pts = np.array([[[0, 0, 0], [1, 0, 0], [2, 0, 0], [np.nan] * 3],    # collinear: two ends
                    [[0, 0, 0], [1, 0, 0], [1, 0, 0], [0, 1, 0]],       # a repeated point
                    [[0, 0, 0], [1, 0, 0], [0.5, 0, 0], [0, 1, 0]],     # a point on an edge
                    [[0, 0, 0], [1, 0, 0], [np.nan] * 3, [np.nan] * 3]], float)
    hull = bos_convex_hull(pts)
    np.testing.assert_array_equal(hull[0, :2, :2], [[0, 0], [2, 0]])
    assert np.isnan(hull[0, 2:]).all()
    for f in (1, 2):
        np.testing.assert_array_equal(hull[f, :3, :2], [[0, 0], [1, 0], [0, 1]])
        assert np.isnan(hull[f, 3]).all()
    assert np.isnan(hull[3]).all()
