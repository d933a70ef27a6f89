"""Participant anthropometry scaled with Winter's proportions (Winter 2009, Fig. 4.1).

All lengths are fractions of standing height H unless stated. The pelvis marker geometry is
Harrington et al.'s (2007) regression inverted and then displaced by the participant's own
error of that regression (``hjc_error_m``), so that the pipeline's hip joint centres carry the
error the regression has in people (see ``config/cohort.yaml`` and ``docs/cohort.md``).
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
    sex: str = "M"
    #: True hip joint centres minus Harrington's prediction, in the pelvis frame (m): the common
    #: part (forward, left, up) of both sides and the error of the inter-HJC width.
    hjc_error_m: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)
    elbow_rad: float = 0.2

    def length(self, key: str) -> float:
        """A Winter length (m) by its ``PROPORTIONS`` key."""
        return PROPORTIONS[key] * self.height_m

    @property
    def hip_width_m(self) -> float:
        """True distance between the hip joint centres (m): Harrington's prediction from the
        inter-ASIS width plus the participant's width error."""
        return 2.0 * (0.33 * self.length("inter_asis") + 0.0073) + self.hjc_error_m[3]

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

    def asis_offset_m(self) -> tuple[float, float, float]:
        """Mid-ASIS position relative to the true hip-centre midpoint in the pelvis frame
        (forward, left, up) (m): Harrington's regression inverted, minus the common part of the
        participant's regression error (the regression then predicts true − error)."""
        pw, pd = self.length("inter_asis"), self.length("asis_psis_depth")
        ex, ey, ez, _ = self.hjc_error_m
        return 0.24 * pd + 0.0099 - ex, -ey, 0.30 * pw + 0.0109 - ez
