"""Exact platform waveforms: square-wave acceleration (equal and opposite phases).

The platform accelerates at ``a`` until it reaches the peak velocity ``v``, optionally cruises,
then decelerates at ``-a`` to rest. With no cruise phase the displacement is ``v**2 / a``
(forward 0.22**2/0.73 = 0.066 m, backward 0.09 m, left/right 0.088 m, large 0.261 m), which are
the thesis magnitudes; a cruise phase is inserted only if the requested displacement is larger.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: Unit vectors of the perturbation directions in the lab frame (x forward, y left).
DIRECTION_AXES = {"forward": (1.0, 0.0), "backward": (-1.0, 0.0),
                  "left": (0.0, 1.0), "right": (0.0, -1.0)}


@dataclass(frozen=True)
class SquareWave:
    """A square-wave-acceleration translation.

    Attributes
    ----------
    accel_mps2 : acceleration magnitude (m/s²).
    peak_velocity_mps : peak velocity (m/s).
    displacement_m : requested displacement (m); at least ``v**2 / a``.
    onset_s : time at which acceleration starts (s).
    """

    accel_mps2: float
    peak_velocity_mps: float
    displacement_m: float
    onset_s: float = 0.0

    @property
    def ramp_s(self) -> float:
        """Duration of the acceleration phase (= deceleration phase), s."""
        return self.peak_velocity_mps / self.accel_mps2

    @property
    def cruise_s(self) -> float:
        """Duration of the constant-velocity phase, s (0 for the thesis waveforms)."""
        minimum = self.peak_velocity_mps ** 2 / self.accel_mps2
        return max(0.0, (self.displacement_m - minimum) / self.peak_velocity_mps)

    @property
    def duration_s(self) -> float:
        return 2 * self.ramp_s + self.cruise_s

    @property
    def peak_velocity_time_s(self) -> float:
        """Time at which the velocity first reaches its peak (end of acceleration), s."""
        return self.onset_s + self.ramp_s

    def acceleration(self, t: np.ndarray) -> np.ndarray:
        """Acceleration (m/s²) at times ``t`` (s): +a, 0, −a, 0 by phase."""
        tau = np.asarray(t, float) - self.onset_s
        t1, t2 = self.ramp_s, self.ramp_s + self.cruise_s
        a = np.zeros_like(tau)
        a[(tau >= 0) & (tau < t1)] = self.accel_mps2
        a[(tau >= t2) & (tau < t2 + t1)] = -self.accel_mps2
        return a

    def velocity(self, t: np.ndarray) -> np.ndarray:
        """Velocity (m/s) at times ``t`` (exact, piecewise linear)."""
        tau = np.asarray(t, float) - self.onset_s
        a, t1, t2 = self.accel_mps2, self.ramp_s, self.ramp_s + self.cruise_s
        v = np.clip(tau, 0, t1) * a
        return v - np.clip(tau - t2, 0, t1) * a

    def position(self, t: np.ndarray) -> np.ndarray:
        """Displacement (m) at times ``t`` (exact, piecewise quadratic)."""
        tau = np.asarray(t, float) - self.onset_s
        a, t1, t2 = self.accel_mps2, self.ramp_s, self.ramp_s + self.cruise_s
        acc = np.clip(tau, 0, t1)
        dec = np.clip(tau - t2, 0, t1)
        after_ramp = np.clip(tau - t1, 0, t2)     # time since peak velocity, up to the stop
        return 0.5 * a * acc ** 2 + a * t1 * after_ramp - 0.5 * a * dec ** 2


def platform_motion(wave: SquareWave | None, direction: str | None, t: np.ndarray
                    ) -> dict[str, np.ndarray]:
    """Platform position, velocity and acceleration along x and y (m, m/s, m/s²).

    Returns a dict of arrays of shape (n, 2) (columns x, y) under keys ``pos``, ``vel``, ``acc``;
    all zero when ``wave`` is None (static and quiet trials).
    """
    t = np.asarray(t, float)
    out = {k: np.zeros((t.size, 2)) for k in ("pos", "vel", "acc")}
    if wave is None:
        return out
    axis = np.asarray(DIRECTION_AXES[direction])
    for key, fn in (("pos", wave.position), ("vel", wave.velocity), ("acc", wave.acceleration)):
        out[key] = fn(t)[:, None] * axis[None, :]
    return out
