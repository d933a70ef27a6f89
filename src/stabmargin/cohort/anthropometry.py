"""The simulator's own body definition: de Leva (1996) segment inertia parameters.

The cohort's ground-truth CoM must not be the pipeline's model (Winter's 13 segments,
``config/segment_models/winter_variants.yaml``) evaluated on the pipeline's landmarks: that
would check only plumbing. The simulated bodies therefore carry a different anthropometric
table, de Leva P. (1996) "Adjustments to Zatsiorsky-Seluyanov's segment inertia parameters",
J Biomech 29(9):1223-1230, Table 4 (sex-specific mass fractions, longitudinal CoM positions and
sagittal radii of gyration, all as fractions of the segment length between de Leva's endpoints),
with 16 links: head (vertex - cervicale), upper trunk (cervicale - xiphion), middle trunk
(xiphion - omphalion), lower trunk (omphalion - mid hip joint centres), upper arm, forearm, hand
(wrist - 3rd metacarpale), thigh, shank (knee - ankle joint centre), foot (heel - toe tip).

Each link is rigid with exactly one body of the planar models (head, upper and middle trunk
with the trunk; lower trunk with the pelvis; arms with the arm link; thigh, shank and foot with
the leg), so its CoM is a point of the simulated multibody state. The values were entered by
hand from the paper's Table 4; ``tests/unit/cohort/test_anthropometry.py`` checks that each
sex's mass fractions sum to 1.
"""
from __future__ import annotations

import numpy as np

#: link -> (proximal landmark, distal landmark) of the skeleton (``skeleton.compose``).
LINKS = {
    "head": ("vertex", "neck"), "upper_trunk": ("neck", "thorax_low"),
    "middle_trunk": ("thorax_low", "omphalion"), "lower_trunk": ("omphalion_pelvis", "hip_mid"),
    "upper_arm_left": ("shoulder_left", "elbow_left"), "upper_arm_right": ("shoulder_right", "elbow_right"),
    "forearm_left": ("elbow_left", "wrist_left"), "forearm_right": ("elbow_right", "wrist_right"),
    "hand_left": ("wrist_left", "hand_left"), "hand_right": ("wrist_right", "hand_right"),
    "thigh_left": ("hip_left", "knee_left"), "thigh_right": ("hip_right", "knee_right"),
    "shank_left": ("knee_left", "ankle_left"), "shank_right": ("knee_right", "ankle_right"),
    "foot_left": ("heel_left", "toe_left"), "foot_right": ("heel_right", "toe_right"),
}

#: de Leva (1996) Table 4 by segment: sex -> (mass fraction, CoM from proximal, sagittal radius
#: of gyration), fractions of body mass and of segment length.
DE_LEVA_1996 = {
    "head":         {"F": (0.0668, 0.4841, 0.271), "M": (0.0694, 0.5002, 0.303)},
    "upper_trunk":  {"F": (0.1545, 0.5050, 0.466), "M": (0.1596, 0.5066, 0.505)},
    "middle_trunk": {"F": (0.1465, 0.4512, 0.433), "M": (0.1633, 0.4502, 0.482)},
    "lower_trunk":  {"F": (0.1247, 0.4920, 0.433), "M": (0.1117, 0.6115, 0.615)},
    "upper_arm":    {"F": (0.0255, 0.5754, 0.278), "M": (0.0271, 0.5772, 0.285)},
    "forearm":      {"F": (0.0138, 0.4559, 0.261), "M": (0.0162, 0.4574, 0.276)},
    "hand":         {"F": (0.0056, 0.7474, 0.531), "M": (0.0061, 0.7900, 0.628)},
    "thigh":        {"F": (0.1478, 0.3612, 0.369), "M": (0.1416, 0.4095, 0.329)},
    "shank":        {"F": (0.0481, 0.4416, 0.271), "M": (0.0433, 0.4459, 0.255)},
    "foot":         {"F": (0.0129, 0.4014, 0.299), "M": (0.0137, 0.4415, 0.257)},
}

#: Landmark positions de Leva's endpoints need beyond the joint centres, as fractions of stature
#: (de Leva 1996 Table 1, male segment lengths over the 1.741 m mean stature): omphalion above
#: the mid hip joint centre (lower trunk 145.7 mm), wrist to 3rd metacarpale (hand 86.2 mm).
OMPHALION_ABOVE_HIPS = 145.7 / 1741.0
HAND_LENGTH = 86.2 / 1741.0


def table(segment: str, sex: str) -> tuple[float, float, float]:
    """(mass fraction, CoM fraction from proximal, sagittal gyration fraction) of a link."""
    base = segment.rsplit("_", 1)[0] if segment.endswith(("_left", "_right")) else segment
    return DE_LEVA_1996[base][sex]


def link_masses(mass_kg: float, sex: str) -> dict[str, float]:
    """Mass (kg) of every link of a body of ``mass_kg``, renormalised to sum to ``mass_kg``
    exactly (Table 4's rounding leaves up to 1e-4 of the body mass)."""
    raw = {name: table(name, sex)[0] for name in LINKS}
    total = sum(raw.values())
    return {name: mass_kg * f / total for name, f in raw.items()}


def link_coms(landmarks: dict[str, np.ndarray], sex: str) -> dict[str, np.ndarray]:
    """CoM (n, 3) of every link from its endpoint landmarks (m)."""
    out = {}
    for name, (prox, dist) in LINKS.items():
        frac = table(name, sex)[1]
        out[name] = landmarks[prox] + frac * (landmarks[dist] - landmarks[prox])
    return out


def whole_body_com(masses: dict[str, float], coms: dict[str, np.ndarray]) -> np.ndarray:
    """Mass-weighted mean (n, 3) of the link CoMs (m)."""
    names = list(masses)
    m = np.array([masses[k] for k in names])
    stacked = np.stack([coms[k] for k in names], axis=0)
    return np.tensordot(m, stacked, axes=1) / m.sum()


def link_inertia(name: str, sex: str, mass_kg: float, length_m: float) -> float:
    """Sagittal moment of inertia (kg m²) of a link about its own CoM."""
    return mass_kg * (table(name, sex)[2] * length_m) ** 2
