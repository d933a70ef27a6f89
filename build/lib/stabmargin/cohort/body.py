"""Participant anthropometry scaled with Winter's proportions (Winter 2009, Fig. 4.1).

All lengths are fractions of standing height H unless stated; the pelvis marker geometry is
chosen so that Harrington et al.'s (2007) regression returns the skeleton's hip joint centres
exactly (noise-free markers), which is what makes the pipeline's hip centres testable.
"""
from __future__ import annotations

from dataclasses import dataclass

#: Heights and lengths as fractions of standing height (Winter 2009; thesis spec Table 6.1).
PROPORTIONS = {
    "ankle_height": 0.039, "knee_height": 0.285, "hip_height": 0.530,
    "thorax_low_height": 0.710, "shoulder_height": 0.818, "neck_height": 0.826,
    "head_centre_height": 0.925, "upper_arm": 0.186, "forearm": 0.146,
    "foot_length": 0.152, "foot_width": 0.055, "shoulder_half_width": 0.105,
    "inter_asis": 0.145, "asis_psis_depth": 0.092, "head_half_width": 0.044,
    "chest_depth": 0.110, "neck_depth": 0.075, "knee_width": 0.060, "ankle_width": 0.042,
    "elbow_width": 0.040, "wrist_width": 0.032, "psis_half_width": 0.026,
    "trochanter_offset": 0.048,
}

#: Radius of gyration about the segment CoM as a fraction of segment length (Winter 2009 T4.1).
GYRATION = {"head": 0.495, "trunk_1": 0.30, "trunk_2_3": 0.30, "trunk_4": 0.30, "pelvis": 0.30,
            "upper_arm_left": 0.322, "upper_arm_right": 0.322, "forearm_hand_left": 0.468,
            "forearm_hand_right": 0.468, "thigh_left": 0.323, "thigh_right": 0.323,
            "shank_foot_left": 0.416, "shank_foot_right": 0.416}


@dataclass(frozen=True)
class Body:
    """Geometry of one participant (SI units).

    Attributes
    ----------
    height_m, mass_kg : standing height and body mass.
    stance_width_m : distance between the ankle joint centres (y).
    fractions : lengths of ``PROPORTIONS`` times height, by the same keys, in metres.
    """

    height_m: float
    mass_kg: float
    stance_width_m: float

    def length(self, key: str) -> float:
        """A Winter length (m) by its ``PROPORTIONS`` key."""
        return PROPORTIONS[key] * self.height_m

    @property
    def hip_width_m(self) -> float:
        """Distance between hip joint centres implied by Harrington's regression (m)."""
        return 2.0 * (0.33 * self.length("inter_asis") + 0.0073)

    @property
    def leg_length_m(self) -> float:
        """Ankle joint centre to hip joint centre with the knee straight (m)."""
        return self.length("hip_height") - self.length("ankle_height")

    @property
    def shank_m(self) -> float:
        return self.length("knee_height") - self.length("ankle_height")

    @property
    def thigh_m(self) -> float:
        return self.length("hip_height") - self.length("knee_height")

    @property
    def trochanteric_height_m(self) -> float:
        """True greater-trochanter height in upright stance (m): the trochanter markers sit
        lateral to the hip joint centres at their height."""
        return self.length("hip_height")

    def asis_offset_m(self) -> tuple[float, float]:
        """Mid-ASIS position relative to the hip-centre midpoint in the pelvis frame
        (forward, up), inverting Harrington's regression (m)."""
        pw, pd = self.length("inter_asis"), self.length("asis_psis_depth")
        return 0.24 * pd + 0.0099, 0.30 * pw + 0.0109
