"""Extrapolated centre of mass, base of support, margin of stability, error metrics."""
from __future__ import annotations

import numpy as np
from scipy.spatial import ConvexHull, QhullError

GRAVITY_M_S2 = 9.81

#: Axis index (lab frame) and sign of the platform motion for each perturbation direction.
DIRECTION_AXIS = {"forward": (0, 1.0), "backward": (0, -1.0), "left": (1, 1.0), "right": (1, -1.0)}
AXIS_NAMES = {0: "ap", 1: "ml"}


def eigenfrequency(leg_length_m: float, gravity_m_s2: float = GRAVITY_M_S2) -> float:
    """Inverted-pendulum eigenfrequency ω0 = sqrt(g / ℓ) in rad/s."""
    return float(np.sqrt(gravity_m_s2 / leg_length_m))


def extrapolated_com(com_m: np.ndarray, com_velocity_m_s: np.ndarray, omega0_hz: float) -> np.ndarray:
    """Hof's extrapolated CoM χ = c + ċ / ω0 (any shape; ω0 in rad/s)."""
    return com_m + com_velocity_m_s / omega0_hz


def bos_bounds(foot_markers_m: np.ndarray, axis: int) -> tuple[np.ndarray, np.ndarray]:
    """Per-frame extremes (b_min, b_max) of the BoS markers (n, k, 3) along one lab axis.

    Missing markers are ignored; a frame with none of them is NaN.
    """
    values = foot_markers_m[:, :, axis]
    seen = ~np.isnan(values).all(axis=1)
    b_min = np.full(values.shape[0], np.nan)
    b_max = np.full(values.shape[0], np.nan)
    b_min[seen] = np.nanmin(values[seen], axis=1)
    b_max[seen] = np.nanmax(values[seen], axis=1)
    return b_min, b_max


def margin_of_stability(xcom_m: np.ndarray, b_min: np.ndarray, b_max: np.ndarray) -> np.ndarray:
    """ξ = min(b_max − χ, χ − b_min): positive while the xCoM is inside the BoS (metres)."""
    return np.minimum(b_max - xcom_m, xcom_m - b_min)


def error_metrics(reference: np.ndarray, other: np.ndarray) -> dict[str, float]:
    """RMS and maximum of |ξ_ref − ξ_m| and Pearson's r over frames where both exist."""
    ok = ~(np.isnan(reference) | np.isnan(other))
    if ok.sum() < 3:
        return {"rms_m": np.nan, "me_m": np.nan, "r": np.nan}
    err = np.abs(reference[ok] - other[ok])
    r = np.corrcoef(reference[ok], other[ok])[0, 1]
    return {"rms_m": float(np.sqrt(np.mean(err ** 2))), "me_m": float(err.max()), "r": float(r)}


def _hull_2d(xy: np.ndarray) -> np.ndarray:
    """Indices of the convex hull of points (p, 2), counter-clockwise from the point with the
    smallest x (then y); collinear points: the two ends."""
    first = np.lexsort((xy[:, 1], xy[:, 0]))
    try:
        idx = ConvexHull(xy).vertices  # counter-clockwise in 2-D
    except QhullError:  # fewer than three non-collinear points
        return np.array([first[0], first[-1]], dtype=int)
    return np.roll(idx, -int(np.flatnonzero(idx == first[0])[0]))


def bos_convex_hull(points_m: np.ndarray) -> np.ndarray:
    """Base of support per frame: horizontal convex hull of the given (foot) points.

    Parameters
    ----------
    points_m : ndarray, shape (n_frames, p, 3)
        Foot marker positions, metres; NaN rows are ignored.

    Returns
    -------
    ndarray, shape (n_frames, p, 3)
        Hull vertices counter-clockwise seen from above (x-y plane), from the point with the
        smallest x (then y), in their measured 3D positions, padded with NaN rows. Frames with
        fewer than three valid points are all NaN; collinear points give the two ends.
    """
    points_m = np.asarray(points_m, float)
    out = np.full_like(points_m, np.nan)
    done = _hull_all_frames(points_m, out)
    for f in np.flatnonzero(~done):  # degenerate frames (near-collinear, repeated points)
        frame = points_m[f]
        pts = frame[np.isfinite(frame).all(axis=1)]
        if len(pts) >= 3:
            hull = pts[_hull_2d(pts[:, :2])]
            out[f, :len(hull)] = hull
    return out


def _hull_all_frames(points_m: np.ndarray, out: np.ndarray) -> np.ndarray:
    """Convex hulls of every frame at once (p is small, n long): the directed edge i -> j is a
    counter-clockwise hull edge when every other point lies strictly to its left; the hull is
    walked from its lexicographically smallest point along those edges. Fills ``out`` for the
    frames it solves and returns them (n,) bool; frames with fewer than three valid points
    count as solved (left NaN), degenerate ones (a triple within rounding of collinear, or
    not exactly one edge out of each vertex) are left to the caller."""
    n, p = points_m.shape[:2]
    valid = np.isfinite(points_m).all(axis=-1)
    xy = np.where(valid[..., None], points_m[..., :2], 0.0)
    d = xy[:, None, :, :] - xy[:, :, None, :]                  # d[f, i, j] = p_j - p_i
    # cross[f, i, j, k] = (p_j - p_i) × (p_k - p_i)
    cross = d[:, :, :, None, 0] * d[:, :, None, :, 1] - d[:, :, :, None, 1] * d[:, :, None, :, 0]
    pair = valid[:, :, None] & valid[:, None, :] & ~np.eye(p, dtype=bool)
    triple = pair[..., None] & valid[:, None, None, :] & ~np.eye(p, dtype=bool)[None, :, None, :] \
        & ~np.eye(p, dtype=bool)[None, None, :, :]
    scale = np.abs(xy).max(axis=(1, 2), initial=0.0) + 1.0
    near = (np.abs(cross) <= 1e-12 * scale[:, None, None, None] ** 2) & triple
    edge = pair & np.where(triple, cross > 0, True).all(axis=-1)  # (n, i, j)
    n_valid = valid.sum(axis=1)
    out_degree = edge.sum(axis=2)
    hull_vertex = out_degree > 0
    solved = (n_valid < 3) | (~near.any(axis=(1, 2, 3)) & (out_degree <= 1).all(axis=1)
                              & (edge.sum(axis=1) == out_degree).all(axis=1)
                              & (hull_vertex.sum(axis=1) >= 3))
    succ = np.argmax(edge, axis=2)                              # (n, p)
    keys = np.where(valid, xy[..., 0], np.inf), np.where(valid, xy[..., 1], np.inf)
    start = np.lexsort((keys[1], keys[0]), axis=-1)[:, 0] if p else np.zeros(n, int)
    rows = np.arange(n)
    order = np.empty((n, p), int)
    order[:, 0] = start
    for t in range(1, p):
        order[:, t] = succ[rows, order[:, t - 1]]
    m = hull_vertex.sum(axis=1)
    todo = solved & (n_valid >= 3)
    # the walk must come back to its start after exactly m edges, every vertex once
    back = succ[rows, order[rows, np.maximum(m - 1, 0)]] == start
    todo &= back & hull_vertex[rows, start]
    # ... and not before (each vertex has one edge in and one out, so the walk is a cycle:
    # back at the start after m edges and not earlier means it went through all m vertices)
    early = ((order[:, 1:] == start[:, None]) & (np.arange(1, p) < m[:, None])).any(axis=1)
    todo &= ~early
    ok_rows = rows[todo]
    solved &= todo | (n_valid < 3)
    for k in np.unique(m[ok_rows]):
        f = ok_rows[m[ok_rows] == k]
        out[f, :k] = points_m[f[:, None], order[f, :k]]
    return solved


def signed_distance_to_polygon(point_xy: np.ndarray, polygon_xy: np.ndarray) -> float:
    """Signed distance (m) from a point to the boundary of a convex polygon.

    Parameters
    ----------
    point_xy : ndarray, shape (2,)
        The point (e.g. the xCoM's x, y), metres.
    polygon_xy : ndarray, shape (p, 2)
        Vertices in order (either orientation), metres; NaN rows are ignored. Two vertices make
        a segment, one a point: both have no inside, so the distance is negative (or 0 on them).

    Returns
    -------
    float
        The distance to the nearest boundary point, positive inside the polygon, negative
        outside, 0 on an edge; NaN if the point or every vertex is missing.
    """
    p = np.asarray(point_xy, float)
    v = np.asarray(polygon_xy, float)
    v = v[np.isfinite(v).all(axis=1)]
    if not np.isfinite(p).all() or len(v) == 0:
        return np.nan
    if len(v) == 1:
        return -float(np.linalg.norm(p - v[0]))
    a, b = v, np.roll(v, -1, axis=0)           # edges a -> b (closing edge included)
    ab = b - a
    length2 = np.einsum("ij,ij->i", ab, ab)
    t = np.clip(np.einsum("ij,ij->i", p - a, ab) / np.where(length2 > 0, length2, 1.0), 0, 1)
    nearest = a + t[:, None] * ab
    dist = float(np.min(np.linalg.norm(p - nearest, axis=1)))
    if len(v) < 3:
        return -dist
    # inside a convex polygon the point is on the same side of every edge
    cross = ab[:, 0] * (p[1] - a[:, 1]) - ab[:, 1] * (p[0] - a[:, 0])
    inside = (cross >= 0).all() or (cross <= 0).all()
    return dist if inside else -dist


def mos_hull(xcom_xy_m: np.ndarray, hull_m: np.ndarray) -> np.ndarray:
    """MoS_hull per frame: signed distance from the xCoM to the boundary of the BoS polygon.

    Parameters
    ----------
    xcom_xy_m : ndarray, shape (n, 2)
        xCoM along x (AP) and y (ML), metres.
    hull_m : ndarray, shape (n, p, 2 or 3)
        BoS polygon per frame (:func:`bos_convex_hull`: vertices in order, NaN-padded), metres.

    Returns
    -------
    ndarray, shape (n,)
        Metres, positive while the xCoM is inside the BoS, negative outside; NaN where the
        xCoM or the polygon is missing or the polygon has fewer than three vertices (a BoS with
        no area, e.g. fewer than three contact markers seen).
    """
    poly = np.asarray(hull_m, float)[..., :2]
    pt = np.asarray(xcom_xy_m, float)
    n, p = poly.shape[:2]
    # bos_convex_hull puts each frame's m vertices first: edge i runs to vertex (i + 1) mod m
    m = np.isfinite(poly).all(axis=-1).sum(axis=1)                          # (n,)
    idx = np.arange(p)
    valid = idx[None, :] < m[:, None]                                        # (n, p)
    nxt = np.where(idx[None, :] + 1 < m[:, None], idx[None, :] + 1, 0)
    a = poly
    ab = np.take_along_axis(poly, nxt[..., None], axis=1) - a
    ap = pt[:, None, :] - a
    length2 = np.einsum("npi,npi->np", ab, ab)
    with np.errstate(invalid="ignore", divide="ignore"):
        t = np.clip(np.einsum("npi,npi->np", ap, ab) / np.where(length2 > 0, length2, 1.0), 0, 1)
        dist = np.linalg.norm(ap - t[..., None] * ab, axis=-1)
        cross = ab[..., 0] * ap[..., 1] - ab[..., 1] * ap[..., 0]
    dist = np.where(valid, dist, np.inf).min(axis=1)
    # inside a convex polygon the point is on the same side of every edge
    inside = (np.where(valid, cross >= 0, True).all(axis=1)
              | np.where(valid, cross <= 0, True).all(axis=1))
    out = np.where(inside, dist, -dist)
    out[(m < 3) | ~np.isfinite(pt).all(axis=1)] = np.nan
    return out
