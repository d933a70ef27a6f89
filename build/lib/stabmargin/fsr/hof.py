"""Hof's (2005) feasible stability region: the one definition used by the FSR stage and the
lateral analysis."""
from __future__ import annotations

import numpy as np


def hof_boundary(cbar, l_b_m: float, bound: str = "upper"):
    """ċ/ω0 (m) at which the xCoM just reaches the right (``upper``: ċ_max/ω0 = −c̄·ℓ_B) or the
    left (``lower``: (1 − c̄)·ℓ_B) boundary of a BoS of width ``l_b_m``; c̄ = 0 over the right
    boundary, 1 over the left, negative = rightward."""
    cbar = np.asarray(cbar, float)
    if bound not in ("upper", "lower"):
        raise ValueError(f"bound {bound!r}: expected 'upper' or 'lower'")
    return -cbar * l_b_m if bound == "upper" else (1.0 - cbar) * l_b_m
