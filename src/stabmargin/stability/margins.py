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
    """Convex hulls of every frame at once (p is small, n long) by gift wrapping: from the
    lexicographically smallest point, the next vertex is the point with no other point to the
    right of the edge towards it (the farthest of collinear ones), until the walk is back.
    Fills ``out`` for the frames it solves and returns them (n,) bool; frames with fewer than
    three valid points count as solved (left NaN); degenerate ones (a point within rounding
    of a hull edge's line, repeated points) are left to the caller."""
    n, p = points_m.shape[:2]
    valid = np.isfinite(points_m).all(axis=-1)
    x = np.where(valid, points_m[..., 0], np.inf)
    y = np.where(valid, points_m[..., 1], np.inf)
    n_valid = valid.sum(axis=1)
    rows = np.arange(n)
    start = np.lexsort((y, x), axis=-1)[:, 0] if p else np.zeros(n, int)
    xv, yv = np.where(valid, x, 0.0), np.where(valid, y, 0.0)
    tol = 1e-12 * (np.maximum(np.abs(xv).max(axis=1, initial=0.0),
                              np.abs(yv).max(axis=1, initial=0.0)) + 1.0) ** 2
    active = n_valid >= 3
    solved = ~active
    order = np.zeros((n, p), int)
    m = np.zeros(n, int)
    cur = start.copy()
    index = np.arange(p)
    for step in range(p):
        if not active.any():
            break
        order[:, step] = cur
        cx, cy = xv[rows, cur], yv[rows, cur]
        dx, dy = xv - cx[:, None], yv - cy[:, None]                 # (n, p) from cur
        d2 = dx ** 2 + dy ** 2
        others = valid & (index[None, :] != cur[:, None])
        nxt = np.argmax(others, axis=1)
        nx, ny, n2 = dx[rows, nxt], dy[rows, nxt], d2[rows, nxt]   # the candidate's offset
        for k in range(p):
            cr = nx * dy[:, k] - ny * dx[:, k]
            better = others[:, k] & ((cr < 0) | ((cr == 0) & (d2[:, k] > n2)))
            nxt = np.where(better, k, nxt)
            nx, ny, n2 = (np.where(better, dx[:, k], nx), np.where(better, dy[:, k], ny),
                          np.where(better, d2[:, k], n2))
        # a point other than the edge's ends within rounding of its line: Qhull decides
        cr = nx[:, None] * dy - ny[:, None] * dx
        close = (np.abs(cr) <= tol[:, None]) & others & (index[None, :] != nxt[:, None])
        active &= ~close.any(axis=1)
        closing = active & (nxt == start)
        m[closing] = step + 1
        solved |= closing
        active &= ~closing
        cur = nxt
    solved &= (m >= 3) | (n_valid < 3)
    ok = solved & (n_valid >= 3)
    for k in np.unique(m[ok]):
        f = rows[ok & (m == k)]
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


def hull_edges(hull_m: np.ndarray) -> dict[str, np.ndarray]:
    """The edges of the BoS polygon of every frame (:func:`bos_convex_hull`'s output, shape
    (n, p, 2 or 3)): ``a`` (n, p, 2) start vertices, ``ab`` (n, p, 2) edge vectors,
    ``length2`` (n, p), ``valid`` (n, p) real edges, ``m`` (n,) vertex counts. Shared by the
    MoS_hull of every model of a trial (their xCoMs differ, the BoS does not)."""
    poly = np.asarray(hull_m, float)[..., :2]
    p = poly.shape[1]
    # bos_convex_hull puts each frame's m vertices first: edge i runs to vertex (i + 1) mod m
    m = np.isfinite(poly).all(axis=-1).sum(axis=1)                          # (n,)
    idx = np.arange(p)
    nxt = np.where(idx[None, :] + 1 < m[:, None], idx[None, :] + 1, 0)
    ab = np.take_along_axis(poly, nxt[..., None], axis=1) - poly
    length2 = np.einsum("npi,npi->np", ab, ab)
    return {"a": poly, "ab": ab, "length2": np.where(length2 > 0, length2, 1.0),
            "valid": idx[None, :] < m[:, None], "m": m}


def mos_hull(xcom_xy_m: np.ndarray, hull_m: np.ndarray | None = None,
             edges: dict[str, np.ndarray] | None = None) -> np.ndarray:
    """MoS_hull per frame: signed distance from the xCoM to the boundary of the BoS polygon.

    Parameters
    ----------
    xcom_xy_m : ndarray, shape (n, 2)
        xCoM along x (AP) and y (ML), metres.
    hull_m : ndarray, shape (n, p, 2 or 3)
        BoS polygon per frame (:func:`bos_convex_hull`: vertices in order, NaN-padded), metres.
    edges : dict, optional
        :func:`hull_edges` of ``hull_m``, computed once for several xCoMs (then ``hull_m`` may
        be omitted).

    Returns
    -------
    ndarray, shape (n,)
        Metres, positive while the xCoM is inside the BoS, negative outside; NaN where the
        xCoM or the polygon is missing or the polygon has fewer than three vertices (a BoS with
        no area, e.g. fewer than three contact markers seen).
    """
    e = edges if edges is not None else hull_edges(hull_m)
    a, ab, valid = e["a"], e["ab"], e["valid"]
    pt = np.asarray(xcom_xy_m, float)
    ap = pt[:, None, :] - a
    with np.errstate(invalid="ignore", divide="ignore"):
        t = np.clip(np.einsum("npi,npi->np", ap, ab) / e["length2"], 0, 1)
        gap = ap - t[..., None] * ab
        dist = np.sqrt(np.einsum("npi,npi->np", gap, gap))
        cross = np.where(valid, ab[..., 0] * ap[..., 1] - ab[..., 1] * ap[..., 0], 0.0)
    dist = np.where(valid, dist, np.inf).min(axis=1)
    # inside a convex polygon the point is on the same side of every edge
    inside = (cross >= 0).all(axis=1) | (cross <= 0).all(axis=1)
    out = np.where(inside, dist, -dist)
    out[(e["m"] < 3) | ~np.isfinite(pt).all(axis=1)] = np.nan
    return out
