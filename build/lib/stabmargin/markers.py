"""Marker trajectories of one trial in SI units and the lab frame (the container every stage
passes on; read and written by ``stabmargin.io.c3d``)."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass
class MarkerData:
    """Marker trajectories of one trial.

    Attributes
    ----------
    points_m : ndarray, shape (n_frames, n_markers, 3)
        Positions in metres, lab frame; NaN where the marker was not seen.
    labels : list of str
        Marker labels, one per column of ``points_m``.
    rate_hz : float
        Sampling rate.
    first_frame : int
        Frame number of the first sample, as stored in the file (1-based in C3D).
    source : str
        Path of the file read, for error messages.
    """

    points_m: np.ndarray
    labels: list[str]
    rate_hz: float
    first_frame: int = 1
    source: str = ""
    meta: dict = field(default_factory=dict)

    @property
    def n_frames(self) -> int:
        return self.points_m.shape[0]

    def index(self, label: str) -> int:
        return self.labels.index(label)

    def marker(self, label: str) -> np.ndarray:
        """Trajectory of one marker, shape (n_frames, 3); KeyError naming the file if absent."""
        try:
            return self.points_m[:, self.labels.index(label), :]
        except ValueError:
            raise KeyError(f"{self.source}: marker '{label}' not in file") from None

    def has(self, label: str) -> bool:
        return label in self.labels

    def subset(self, labels: list[str]) -> "MarkerData":
        """The markers of ``labels`` that the file has, in that order."""
        keep = [lab for lab in labels if lab in self.labels]
        idx = [self.labels.index(lab) for lab in keep]
        return MarkerData(self.points_m[:, idx, :], keep, self.rate_hz, self.first_frame,
                          self.source, dict(self.meta))
