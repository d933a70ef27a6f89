"""Experimental conditions of the FSR (platform waveform, initial contact) and the phase mesh.

The platform is prescribed in every condition (at rest for S-type, the rest of the leftward
square-wave waveform for Pmid/Ppeak), so the platform acceleration is piecewise constant. The mesh
is split into segments whose boundaries are (a) the double -> single support switch time and
(b) the waveform's acceleration jumps; inside a segment nodes are evenly spaced. Aligning the mesh
with the jumps keeps trapezoidal integration of the platform (and of the inertial load it puts on
the body) exact; it is our documented replacement for "N evenly spaced nodes over [t0, tf]".
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

# "Pt": the perturbation at an instant t of the platform waveform (the time-resolved FSR)
CATEGORIES = {"S": "S", "S_left": "S'", "S_right": "S''", "Pmid": "S", "Ppeak": "S", "Pt": "S"}
TIME_TOL_S = 1e-9


@dataclass(frozen=True)
class Condition:
    """One FSR condition.

    Attributes
    ----------
    name : {"S", "S_left", "S_right", "Pmid", "Ppeak"}
    initial_contact : {"ds", "ss"}
        Double support (left foot flat on the platform) or single support at t0.
    stance : {"right", "left"}
        The foot the body stands on in single support (and ends on): right for every condition
        but S' (single support on the left foot, the mirror of S'').
    v0_m_s : float
        Platform velocity at t0 (m/s, + = leftward).
    pieces : tuple of (t_end_s, acc_m_s2)
        Platform acceleration acc until t_end (from the previous t_end); afterwards 0.
    platform_time_s : float or None
        For the time-resolved FSR (name "Pt"): the instant of the platform waveform, s after
        its onset, at which the point starts; None for the thesis' conditions.
    """

    name: str
    initial_contact: str
    v0_m_s: float = 0.0
    pieces: tuple = field(default_factory=tuple)
    stance: str = "right"
    platform_time_s: float | None = None

    @property
    def category(self) -> str:
        return CATEGORIES[self.name]

    def acceleration(self, t: float) -> float:
        """Platform acceleration at time t (s), m/s^2; right-continuous."""
        for t_end, acc in self.pieces:
            if t < t_end:
                return acc
        return 0.0

    def events(self) -> list[float]:
        return [t for t, _ in self.pieces]

    def platform_state(self, t: float) -> tuple[float, float]:
        """Exact platform (position m, velocity m/s) relative to its t0 position."""
        x, v, t0 = 0.0, self.v0_m_s, 0.0
        for t_end, acc in list(self.pieces) + [(float("inf"), 0.0)]:
            dt = min(t, t_end) - t0
            if dt <= 0:
                break
            x, v, t0 = x + v * dt + 0.5 * acc * dt ** 2, v + acc * dt, t0 + dt
        return x, v


def make_condition(name: str, cfg: dict) -> Condition:
    """Condition by name from the YAML ``perturbation`` section."""
    acc, vp = cfg["perturbation"]["acceleration_m_s2"], cfg["perturbation"]["peak_velocity_m_s"]
    t_acc = vp / acc  # duration of each half of the square wave
    if name == "S":
        return Condition(name, "ds")
    if name == "S_left":   # S': single support on the left foot for the whole motion
        return Condition(name, "ss", stance="left")
    if name == "S_right":  # S'': single support on the right foot
        return Condition(name, "ss")
    if name == "Pmid":  # v = vp/2: half the acceleration phase left, then the deceleration
        return Condition(name, "ds", vp / 2, ((t_acc / 2, acc), (t_acc * 1.5, -acc)))
    if name == "Ppeak":  # v = vp at deceleration onset
        return Condition(name, "ds", vp, ((t_acc, -acc),))
    raise ValueError(f"unknown condition {name!r}")


def ds_phase_cap_s(cond: Condition, ocp_cfg: dict) -> float:
    """Longest double-support phase (s): ``ds_max_duration_s``, and never closer than 20 ms to
    the platform's first acceleration jump (the phase's mesh segment has one acceleration)."""
    return min([ocp_cfg["ds_max_duration_s"]] + [e - 0.02 for e in cond.events()])


def waveform_duration_s(cfg: dict) -> float:
    """Duration of the square-wave waveform (acceleration + deceleration), s."""
    p = cfg["perturbation"]
    return 2 * p["peak_velocity_m_s"] / p["acceleration_m_s2"]


def perturbation_instant(platform_time_s: float, cfg: dict) -> Condition:
    """The perturbation condition that starts ``platform_time_s`` after the waveform's onset:
    the platform at that instant's velocity, then the rest of the waveform.

    At the instants of P1 (half the peak velocity, accelerating) and P2 (the peak velocity)
    this is exactly the Pmid and Ppeak condition (the same numbers, not recomputed); from the
    end of the deceleration on the platform is at rest (the S condition).
    """
    p = cfg["perturbation"]
    acc, vp = p["acceleration_m_s2"], p["peak_velocity_m_s"]
    t_acc, tau = vp / acc, float(platform_time_s)
    if tau < -TIME_TOL_S:
        raise ValueError(f"platform time {tau} s: the waveform starts at 0")
    for name, at in (("Pmid", t_acc / 2), ("Ppeak", t_acc)):
        if abs(tau - at) < TIME_TOL_S:
            return replace(make_condition(name, cfg), name="Pt", platform_time_s=tau)
    if tau < t_acc:
        pieces, v0 = ((t_acc - tau, acc), (2 * t_acc - tau, -acc)), acc * tau
    elif tau < 2 * t_acc - TIME_TOL_S:
        pieces, v0 = ((2 * t_acc - tau, -acc),), acc * (2 * t_acc - tau)
    else:
        pieces, v0 = (), 0.0
    return Condition("Pt", "ds", v0, pieces, platform_time_s=tau)


def surface_instants(cfg: dict) -> list[float]:
    """Instants (s after onset) of the time-resolved FSR: every ``fsr.surface.step_s`` from the
    onset to the end of the deceleration, with the instants of P1 and P2 always among them."""
    step = float(cfg["fsr"]["surface"]["step_s"])
    if step <= 0:
        raise ValueError(f"fsr.surface.step_s must be positive, got {step}")
    end = waveform_duration_s(cfg)
    t_acc = end / 2
    grid = np.arange(0.0, end + step / 2, step)
    grid = np.append(grid[grid < end - TIME_TOL_S], [end, t_acc / 2, t_acc])
    grid = np.unique(np.round(grid, 9))
    return [float(t) for t in grid]


@dataclass(frozen=True)
class Segment:
    """Mesh segment: contact mode, platform acceleration, number of intervals, time bounds.

    ``start``/``end`` are symbolic tags: a float (fixed time), "tds" (switch time) or "tf".
    """

    mode: str
    acc: float
    n: int
    start: object
    end: object


def build_mesh(cond: Condition, n_nodes: int, ds_intervals: int, tf_nominal: float = 1.0,
               tds_nominal: float = 0.05) -> list[Segment]:
    """Split ``n_nodes - 1`` intervals over the segments (at least 2 per single-support piece).

    ``ds_intervals = 0`` (or a single-support start) gives no double-support segment.
    """
    segs, t0 = [], 0.0
    n_left = n_nodes - 1
    if cond.initial_contact == "ds" and ds_intervals > 0:
        segs.append(Segment("ds", cond.acceleration(0.0), ds_intervals, 0.0, "tds"))
        n_left -= ds_intervals
        t0 = "tds"
    bounds = [t0] + cond.events() + ["tf"]
    nominal = {"tds": tds_nominal, "tf": tf_nominal}
    durs = [max(nominal.get(b, b) - nominal.get(a, a), 1e-3) for a, b in zip(bounds, bounds[1:])]
    alloc = _allocate(durs, n_left, minimum=2)
    for (a, b), n in zip(zip(bounds, bounds[1:]), alloc):
        t_mid = 0.5 * (nominal.get(a, a) + nominal.get(b, b))
        segs.append(Segment("ss", cond.acceleration(t_mid if b != "tf" else 1e9), n, a, b))
    return segs


def _allocate(durations, total, minimum):
    if total < minimum * len(durations):
        raise ValueError("too few mesh nodes for the number of mesh segments")
    n = [minimum] * len(durations)
    rest = total - sum(n)
    share = [d / sum(durations) * rest for d in durations]
    n = [k + int(s) for k, s in zip(n, share)]
    order = sorted(range(len(n)), key=lambda i: share[i] - int(share[i]), reverse=True)
    for i in order[: total - sum(n)]:
        n[i] += 1
    return n
