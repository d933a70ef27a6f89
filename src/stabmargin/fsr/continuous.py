"""The continuous FSR: each condition's boundary between its solved c̄ points, and the
time-resolved FSR's boundary surface between its solved (c̄, t) points (no CasADi needed)."""
from __future__ import annotations

import warnings

import numpy as np
import pandas as pd
from scipy.interpolate import CubicSpline, PchipInterpolator, interp1d

from .hof import hof_boundary

INTERPOLANTS = ("pchip", "cubic")


def continuous_fsr(rows: list[dict], l_b_m: float, step: float = 0.01,
                   conditions=("S", "Pmid", "Ppeak"),
                   interpolant: str = "pchip") -> dict[str, np.ndarray]:
    """Each condition's upper boundary over cbar in [0, 1] (and Hof's), by ``interpolant``:
    ``pchip`` (default; shape-preserving piecewise-cubic Hermite: no overshoot between the 4-5
    points, monotone data stay monotone) or ``cubic`` (the thesis' cubic spline, not-a-knot).

    Failed points are left out with a warning and never bridged: the curve is NaN between the
    converged neighbours of a failed interior point, and outside the range of converged cbar
    (no extrapolation). With fewer than 4 points the cubic spline degrades to quadratic/linear
    interpolation (warned; PCHIP needs 2), with fewer than 2 the column is NaN.
    """
    if interpolant not in INTERPOLANTS:
        raise ValueError(f"continuous FSR interpolant {interpolant!r}: expected one of {INTERPOLANTS}")
    grid = np.round(np.arange(0.0, 1.0 + step / 2, step), 10)
    out = {"cbar": grid, "Hof": hof_boundary(grid, l_b_m)}
    for c in conditions:
        pts = [r for r in rows if r["condition"] == c and r["bound"] == "upper"
               and 0 <= r["cbar"] <= 1]
        bad = sorted(r["cbar"] for r in pts if not r.get("success"))
        if bad:
            warnings.warn(f"continuous FSR {c}: failed points left out at cbar={bad}")
        ok = sorted((r["cbar"], r["boundary_m"]) for r in pts if r.get("success"))
        x = np.array([a for a, _ in ok])
        y = np.array([b for _, b in ok])
        if len(x) >= 2 and interpolant == "pchip":
            out[c] = PchipInterpolator(x, y, extrapolate=False)(grid)
        elif len(x) >= 4:
            out[c] = CubicSpline(x, y)(grid)
        elif len(x) >= 2:
            warnings.warn(f"continuous FSR {c}: only {len(x)} points, lower-order interpolation")
            out[c] = interp1d(x, y, kind="quadratic" if len(x) == 3 else "linear",
                              fill_value="extrapolate")(grid)
        else:
            warnings.warn(f"continuous FSR {c}: fewer than 2 converged points")
            out[c] = np.full_like(grid, np.nan)
        if len(x) and (x.min() > 0 or x.max() < 1):  # never extrapolate over failed ends
            warnings.warn(f"continuous FSR {c}: NaN outside converged cbar [{x.min()}, {x.max()}]")
        for cb in bad:
            below, above = x[x < cb], x[x > cb]
            if len(below) and len(above):
                warnings.warn(f"continuous FSR {c}: NaN between cbar {below.max()} and "
                              f"{above.min()} (failed point at {cb})")
        out[c] = np.where(unbridged(grid, x, bad), out[c], np.nan)
    return out


def unbridged(xq: np.ndarray, x_ok: np.ndarray, x_bad) -> np.ndarray:
    """Where an interpolant through the converged points ``x_ok`` may be used at ``xq``: inside
    their range (never extrapolated) and not between the converged neighbours of a failed
    point of ``x_bad`` (never bridged)."""
    xq, x_ok = np.asarray(xq, float), np.asarray(x_ok, float)
    if not len(x_ok):
        return np.zeros(xq.shape, bool)
    ok = (xq >= x_ok.min() - 1e-12) & (xq <= x_ok.max() + 1e-12)
    for xb in x_bad:
        below, above = x_ok[x_ok < xb], x_ok[x_ok > xb]
        if len(below) and len(above):
            ok &= ~((xq > below.max() + 1e-12) & (xq < above.min() - 1e-12))
    return ok


def pchip_unbridged(x: np.ndarray, y: np.ndarray):
    """Shape-preserving (PCHIP) interpolant through the finite values of ``y`` (1-D, over
    increasing ``x``), as a function of the query points; NaN values are failed points: left
    out, never bridged, never extrapolated over (:func:`unbridged`). Fewer than 2 finite
    values: NaN everywhere. Built once, evaluated as often as needed."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    good = np.isfinite(y)
    if good.sum() < 2:
        return lambda xq: np.full(np.shape(xq), np.nan)
    spline = PchipInterpolator(x[good], y[good], extrapolate=False)
    x_ok, x_bad = x[good], x[~good]

    def evaluate(xq):
        xq = np.asarray(xq, float)
        return np.where(unbridged(xq, x_ok, x_bad), spline(xq), np.nan)

    return evaluate


class BoundarySurface:
    """ċ_max(c̄, t)/ω0 (m) of one start-state rule, from the solved points.

    Shape-preserving in both directions: at every instant a PCHIP in c̄ through the converged
    points onto the grid ``cbar_step`` (the continuous FSR's ``fsr.continuous_step``, so that at
    the instants of P1/P2 the surface is interpolated exactly as the continuous Pmid/Ppeak
    boundaries are), then along t a PCHIP per grid column; between grid columns linear in c̄,
    as the lateral analysis reads the continuous FSR. NaN where it would bridge or extrapolate
    over failed points, in c̄ or in t. After the last instant (the end of the deceleration)
    the platform is at rest and stays so: the last instant's boundary holds.

    Parameters
    ----------
    points : DataFrame
        Rows of one rule: ``platform_time_s``, ``cbar``, ``boundary_m``, ``success``.
    cbar_step : float
        Grid step in c̄.
    """

    def __init__(self, points: pd.DataFrame, cbar_step: float = 0.01):
        pts = points.sort_values(["platform_time_s", "cbar"])
        ok = pts["success"].astype(str).str.lower() == "true"
        self.instants = np.array(sorted(pts["platform_time_s"].unique()), float)
        self.cbar = np.round(np.arange(0.0, 1.0 + cbar_step / 2, cbar_step), 10)
        self.grid = np.full((len(self.instants), len(self.cbar)), np.nan)
        for i, tau in enumerate(self.instants):
            at = pts[np.isclose(pts["platform_time_s"], tau)]
            y = np.where(ok[at.index], at["boundary_m"].astype(float), np.nan)
            self.grid[i] = pchip_unbridged(at["cbar"].to_numpy(float), y)(self.cbar)
        # along t, one interpolant per c̄ grid column, built once for every later query
        self._columns = [pchip_unbridged(self.instants, self.grid[:, j])
                         for j in range(len(self.cbar))] if len(self.instants) > 1 else []

    def at_instants(self, platform_time_s: np.ndarray) -> np.ndarray:
        """The surface on the c̄ grid at the given times: (n_times, n_cbar), m."""
        tq = np.clip(np.atleast_1d(np.asarray(platform_time_s, float)), self.instants[0],
                     self.instants[-1])
        if len(self.instants) == 1:
            return np.repeat(self.grid, len(tq), axis=0)
        return np.column_stack([column(tq) for column in self._columns])

    def __call__(self, cbar, platform_time_s) -> np.ndarray:
        """Boundary (m) at each (c̄, t) pair; NaN outside c̄ in [0, 1] or where undefined."""
        c = np.atleast_1d(np.asarray(cbar, float))
        t = np.broadcast_to(np.asarray(platform_time_s, float), c.shape)
        times, inverse = np.unique(t, return_inverse=True)
        rows = self.at_instants(times)[inverse.ravel()]
        out = np.array([np.interp(ci, self.cbar, row, left=np.nan, right=np.nan)
                        for ci, row in zip(c.ravel(), rows)])
        inside = (c.ravel() >= -1e-9) & (c.ravel() <= 1 + 1e-9)
        return np.where(inside, out, np.nan).reshape(c.shape)
