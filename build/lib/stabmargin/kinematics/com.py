"""Segment and whole-body centre of mass."""
from __future__ import annotations

from collections.abc import Callable

import numpy as np

from stabmargin.kinematics.segments import SegmentModel


def segment_coms(model: SegmentModel, landmark: Callable[[str], np.ndarray],
                 names: list[str] | None = None) -> dict[str, np.ndarray]:
    """CoM (n_frames, 3) of each segment: proximal + com_fraction · (distal − proximal)."""
    out = {}
    for name in names or list(model.segments):
        s = model.segments[name]
        prox, dist = landmark(s.proximal), landmark(s.distal)
        out[name] = prox + s.com_fraction * (dist - prox)
    return out


def whole_body_com(fractions: dict[str, float], seg_coms: dict[str, np.ndarray]) -> np.ndarray:
    """Mass-weighted mean of segment CoMs, c = Σ ρᵢ cᵢ (fractions already sum to 1).

    A frame where any segment is missing is NaN: a CoM is never computed from part of the body.
    """
    return sum(rho * seg_coms[name] for name, rho in fractions.items())


def variant_coms(model: SegmentModel, landmark: Callable[[str], np.ndarray]) -> dict[str, np.ndarray]:
    """Whole-body CoM (n_frames, 3) of every variant of the model."""
    seg = segment_coms(model, landmark)
    return {v: whole_body_com(model.mass_fractions(v), seg) for v in model.variants}
