"""Vicon Plug-in Gait joint centres and segment points, from markers and subject measurements.

The definitions are Vicon's published ones (Plug-in Gait Reference Guide: "Lower body modelling",
"Upper body modelling", "Kinetic modelling"), as pyCGM (Schwartz & Dixon 2018, MIT licence,
``pyCGM.py``: ``pelvisJointCenter``, ``hipJointCenter``, ``kneeJointCenter``,
``ankleJointCenter``, ``findJointC``, ``handJointCenter``; ``kinetics.py``: ``find_L5``,
``get_kinetics``) implements them; the code here is written from those definitions, not copied.
Every length is in metres; every point (n_frames, 3) in the lab frame. Against Vicon's own
segment outputs in three real files (``tests/unit/test_plugin_gait_com.py``): hip, knee and ankle
centres, the pelvis origin's hip midpoint and the thorax origin equal Vicon's to < 0.01 mm, wrist
centre and hand end to < 0.35 mm; shoulder 3-8 mm and, through it, elbow 0.5-4 mm.

Points (names for the ``plugin_gait`` landmark of a marker set, side ``left``/``right``):

``pelvis_origin``
    mid-ASIS. Pelvis frame (Kadaba 1990): y = LASI − RASI, x = mid-ASIS − mid-PSIS made
    orthogonal to y (Gram–Schmidt), z = x × y.
``hip_<side>``
    Davis et al. (1991) regression in the pelvis frame: C = 0.115·L − 0.0153 m (L the mean leg
    length), θ = 0.5 rad, β = 0.314 rad, d_AT the ASIS–trochanter distance (measured, or
    0.1288·L_side − 0.04856 m), r the marker radius, a half the inter-ASIS distance (measured,
    or the mean LASI–RASI distance of the trial):
    x = C cosθ sinβ − (d_AT + r) cosβ, y = ±(a − C sinθ) (left +), z = −C cosθ cosβ − (d_AT + r) sinβ.
``hip_mid``, ``l5``
    the hip centres' midpoint, and L5 = hip_mid + 0.925 × (inter-hip distance) along pelvis z
    (PiG's kinetic pelvis: its length is that distance, its CoM at 0.895 of hip_mid → L5).
``knee_<side>``, ``ankle_<side>``
    the chord function (:func:`chord_joint_centre`): the knee centre from THI, the hip centre and
    KNE at knee width / 2 + r from KNE; the ankle centre from TIB, the knee centre and ANK at
    ankle width / 2 + r from ANK (no tibial torsion).
``toe_<side>``
    the TOE marker (the foot's distal end; its CoM at 0.5 of ankle centre → toe).
``c7``, ``thorax_origin``
    the thorax frame: z = mid(C7, CLAV) − mid(T10, STRN) (up), x = mid(CLAV, STRN) −
    mid(C7, T10) made orthogonal to z (forward). ``c7`` is the C7 marker moved half a marker
    diameter forward (the vertebra, not the skin). ``thorax_origin`` is CLAV moved half a
    marker diameter backward (Vicon's TRXO, to < 0.01 mm).
``thorax_com``
    the thorax CoM at 0.63 of c7 → l5, with L5 "localised to the thorax" (Vicon's guide): the
    point is fixed in the thorax frame (origin ``thorax_origin``, x, z above, y = z × x), at the
    trial's mean of its thorax-frame coordinates. Against Vicon Nexus 2.6's CentreOfMass this
    takes the SD of the whole-body difference from 0.6-1.0 mm (the point on the moving line) to
    0.1-0.25 mm.
``shoulder_<side>``
    at shoulder offset + r from SHO with the angle thorax origin–centre–SHO a right angle, in the
    plane of the thorax z axis (downward); Vicon's own wand is not reproduced: 3-4 mm from
    Vicon's LCLO/RCLO.
``elbow_<side>``, ``wrist_<side>``, ``hand_<side>``
    the elbow centre at elbow width / 2 + r from ELB with the angle shoulder centre–elbow
    centre–ELB a right angle, along the normal of the plane of the wrist-bar midpoint, the
    shoulder centre and ELB (this reproduces Vicon's LHUO/RHUO to < 0.1 mm given Vicon's
    shoulder centre); the wrist centre the wrist-bar midpoint moved by wrist width / 2
    + r perpendicular to the bar and to the forearm (medially); the hand point by the chord
    function from the wrist-bar midpoint, the wrist centre and FIN at hand thickness / 2 + r.
``hand_end_<side>``
    the wrist centre + 2 × (hand point − wrist centre): Vicon's hand segment end (LHNO/RHNO).
``head_centre``, ``head_front``
    the mean of LFHD, RFHD, LBHD, RBHD (the head's CoM) and the midpoint of LFHD, RFHD.

Subject measurements (keys of the ``subject`` mapping, SI; the names of the participant sheet
and of ``io.processing``): ``marker_diameter_m``, ``leg_length_<side>_m``,
``knee_width_<side>_m``, ``ankle_width_<side>_m``; optional ``inter_asis_distance_m``,
``asis_trochanter_distance_<side>_m``; for the arms ``shoulder_offset_<side>_m``,
``elbow_width_<side>_m``, ``wrist_width_<side>_m``, ``hand_thickness_<side>_m``.
"""
from __future__ import annotations

from collections.abc import Callable, Mapping

import numpy as np

SIDES = {"left": "L", "right": "R"}
DAVIS_THETA_RAD = 0.5
DAVIS_BETA_RAD = 0.314
L5_HIP_RATIO = 0.925  # pelvis length / inter-hip distance (Vicon's kinetic pelvis)


class SubjectMeasurementError(ValueError):
    """A Plug-in Gait point needs a subject measurement that was not given."""


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def pelvis_frame(lasi, rasi, lpsi, rpsi) -> tuple[np.ndarray, np.ndarray]:
    """Pelvis origin (mid-ASIS, (n, 3)) and axes (n, 3, 3), columns x (forward), y (left), z (up)."""
    origin = 0.5 * (lasi + rasi)
    y = _unit(lasi - rasi)
    back_to_front = origin - 0.5 * (lpsi + rpsi)
    x = _unit(back_to_front - np.sum(back_to_front * y, axis=-1, keepdims=True) * y)
    return origin, np.stack([x, y, np.cross(x, y)], axis=-1)


def davis_hip_centres(origin, axes, mean_leg_length_m: float, inter_asis_m: float,
                      asis_trochanter_m: Mapping[str, float], marker_radius_m: float
                      ) -> dict[str, np.ndarray]:
    """Left and right hip centres (n, 3) by Davis et al. (1991) in the pelvis frame.

    Parameters
    ----------
    origin, axes : :func:`pelvis_frame`'s output.
    mean_leg_length_m : mean of the two leg lengths, m.
    inter_asis_m : inter-ASIS distance, m.
    asis_trochanter_m : side -> ASIS–trochanter distance, m.
    marker_radius_m : half the marker diameter, m.
    """
    c = 0.115 * mean_leg_length_m - 0.0153
    theta, beta = DAVIS_THETA_RAD, DAVIS_BETA_RAD
    out = {}
    for side, sign in (("left", 1.0), ("right", -1.0)):
        depth = asis_trochanter_m[side] + marker_radius_m
        local = np.array([c * np.cos(theta) * np.sin(beta) - depth * np.cos(beta),
                          sign * (0.5 * inter_asis_m - c * np.sin(theta)),
                          -c * np.cos(theta) * np.cos(beta) - depth * np.sin(beta)])
        out[side] = origin + np.einsum("nij,j->ni", axes, local)
    return out


def chord_joint_centre(a, b, c, delta_m: float) -> np.ndarray:
    """Plug-in Gait's chord function: the joint centre J (n, 3) in the plane of a, b, c with
    |J − c| = ``delta_m`` and the angle b–J–c a right angle.

    ``c`` is the lateral marker at the joint, ``b`` the proximal joint centre, ``a`` the wand
    (or other marker) that fixes the plane; J lies on the side of line b–c given by
    ``n × (b − c)``, n = (a − c) × (b − c), as pyCGM's ``findJointC``.
    """
    normal = _unit(np.cross(a - c, b - c))
    return chord_point(b, c, delta_m, np.cross(normal, _unit(b - c)))


def chord_point(b, c, delta_m: float, toward) -> np.ndarray:
    """The point J (n, 3) at ``delta_m`` from c with the angle b–J–c a right angle, in the
    plane of b − c and the unit vector ``toward`` (n, 3) (perpendicular to b − c), on its side."""
    bc = b - c
    d = np.linalg.norm(bc, axis=-1, keepdims=True)
    cos_phi = delta_m / d
    sin_phi = np.sqrt(np.clip(1.0 - cos_phi ** 2, 0.0, None))
    return c + delta_m * (cos_phi * bc / d + sin_phi * toward)


class PluginGaitPoints:
    """The Plug-in Gait points of one trial, computed on demand and cached.

    Parameters
    ----------
    marker : label -> (n, 3) m (e.g. a ``LandmarkResolver``).
    subject : the subject measurements (see the module docstring), SI.
    source : the trial's file, for error messages.
    """

    def __init__(self, marker: Callable[[str], np.ndarray], subject: Mapping[str, float] | None,
                 source: str = ""):
        self.marker, self.subject, self.source = marker, dict(subject or {}), source
        self._cache: dict[str, np.ndarray] = {}

    def measurement(self, key: str) -> float:
        value = self.subject.get(key)
        if value is None or not np.isfinite(value) or value <= 0:
            raise SubjectMeasurementError(
                f"{self.source}: Plug-in Gait needs the subject measurement '{key}' (participant "
                "sheet column, or the C3D PROCESSING group), and none was given")
        return float(value)

    def __call__(self, name: str) -> np.ndarray:
        if name not in self._cache:
            method, side = (name.rsplit("_", 1) + [""])[:2]
            if side in SIDES and method in SIDED_POINTS:
                self._cache[name] = getattr(self, f"_{method}")(side)
            elif name in POINT_MARKERS and name not in SIDED_POINTS:
                self._cache[name] = getattr(self, f"_{name}")()
            else:
                raise KeyError(f"'{name}' is not a Plug-in Gait point (one of "
                               f"{', '.join(sorted(POINT_MARKERS))}, sided ones with _left/_right)")
        return self._cache[name]

    @property
    def radius_m(self) -> float:
        return 0.5 * self.measurement("marker_diameter_m")

    def _m(self, side: str, label: str) -> np.ndarray:
        return self.marker(SIDES[side] + label)

    def _pelvis(self):
        if "_pelvis_axes" not in self._cache:
            origin, axes = pelvis_frame(*(self.marker(m) for m in ("LASI", "RASI", "LPSI", "RPSI")))
            self._cache["pelvis_origin"], self._cache["_pelvis_axes"] = origin, axes
        return self._cache["pelvis_origin"], self._cache["_pelvis_axes"]

    def _pelvis_origin(self):
        return self._pelvis()[0]

    def _hip(self, side):
        origin, axes = self._pelvis()
        legs = {s: self.measurement(f"leg_length_{s}_m") for s in SIDES}
        inter_asis = self.subject.get("inter_asis_distance_m")
        if not inter_asis or not np.isfinite(inter_asis):  # measured from the markers
            inter_asis = float(np.nanmean(np.linalg.norm(self.marker("LASI") - self.marker("RASI"),
                                                         axis=-1)))
        asis_troch = {}
        for s in SIDES:
            given = self.subject.get(f"asis_trochanter_distance_{s}_m")
            asis_troch[s] = given if given and np.isfinite(given) else 0.1288 * legs[s] - 0.04856
        hips = davis_hip_centres(origin, axes, 0.5 * (legs["left"] + legs["right"]), inter_asis,
                                 asis_troch, self.radius_m)
        self._cache["hip_left"], self._cache["hip_right"] = hips["left"], hips["right"]
        return hips[side]

    def _hip_mid(self):
        return 0.5 * (self("hip_left") + self("hip_right"))

    def _l5(self):
        width = np.linalg.norm(self("hip_left") - self("hip_right"), axis=-1, keepdims=True)
        return self("hip_mid") + L5_HIP_RATIO * width * self._pelvis()[1][:, :, 2]

    def _knee(self, side):
        delta = 0.5 * self.measurement(f"knee_width_{side}_m") + self.radius_m
        return chord_joint_centre(self._m(side, "THI"), self(f"hip_{side}"), self._m(side, "KNE"),
                                  delta)

    def _ankle(self, side):
        delta = 0.5 * self.measurement(f"ankle_width_{side}_m") + self.radius_m
        return chord_joint_centre(self._m(side, "TIB"), self(f"knee_{side}"), self._m(side, "ANK"),
                                  delta)

    def _toe(self, side):
        return self._m(side, "TOE")

    def _thorax_axes(self) -> tuple[np.ndarray, np.ndarray]:
        c7, clav, t10, strn = (self.marker(m) for m in ("C7", "CLAV", "T10", "STRN"))
        z = _unit(0.5 * (c7 + clav) - 0.5 * (t10 + strn))
        forward = 0.5 * (clav + strn) - 0.5 * (c7 + t10)
        x = _unit(forward - np.sum(forward * z, axis=-1, keepdims=True) * z)
        return x, z

    def _c7(self):
        return self.marker("C7") + self.radius_m * self._thorax_axes()[0]

    def _thorax_origin(self):
        return self.marker("CLAV") - self.radius_m * self._thorax_axes()[0]

    def _thorax_com(self):
        # PiG's thorax length runs from C7 (moved forward) to L5 "localised to the thorax": the
        # CoM, 0.63 of the way, is a point fixed in the thorax frame; here its thorax-frame
        # coordinates are the trial's mean (the line's point moves with the pelvis otherwise)
        x, z = self._thorax_axes()
        axes = np.stack([x, np.cross(z, x), z], axis=-1)
        origin = self("thorax_origin")
        on_line = self("c7") + 0.63 * (self("l5") - self("c7"))
        local = np.nanmean(np.einsum("nji,nj->ni", axes, on_line - origin), axis=0)
        return origin + np.einsum("nij,j->ni", axes, local)

    def _shoulder(self, side):
        offset = self.measurement(f"shoulder_offset_{side}_m") + self.radius_m
        shoulder, origin = self._m(side, "SHO"), self("thorax_origin")
        u = _unit(origin - shoulder)
        down = -self._thorax_axes()[1]
        toward = _unit(down - np.sum(down * u, axis=-1, keepdims=True) * u)
        return chord_point(origin, shoulder, offset, toward)

    def _wrist_bar(self, side):
        return 0.5 * (self._m(side, "WRA") + self._m(side, "WRB"))

    def _elbow(self, side):
        delta = 0.5 * self.measurement(f"elbow_width_{side}_m") + self.radius_m
        shoulder, elbow = self(f"shoulder_{side}"), self._m(side, "ELB")
        # Vicon's elbow centre lies on the chord circle a quarter turn from the plane of the
        # wrist bar, shoulder centre and ELB: along that plane's normal (to the lateral side's
        # opposite, + on the left, − on the right)
        normal = _unit(np.cross(self._wrist_bar(side) - elbow, shoulder - elbow))
        sign = 1.0 if side == "left" else -1.0
        return chord_point(shoulder, elbow, delta, sign * normal)

    def _wrist(self, side):
        bar = self._wrist_bar(side)
        x = _unit(self._m(side, "WRA") - self._m(side, "WRB"))
        z = _unit(self(f"elbow_{side}") - bar)
        y = _unit(np.cross(z, x))
        sign = 1.0 if side == "right" else -1.0
        return bar + sign * (0.5 * self.measurement(f"wrist_width_{side}_m") + self.radius_m) * y

    def _hand(self, side):
        delta = 0.5 * self.measurement(f"hand_thickness_{side}_m") + self.radius_m
        return chord_joint_centre(self._wrist_bar(side), self(f"wrist_{side}"),
                                  self._m(side, "FIN"), delta)

    def _hand_end(self, side):
        # Vicon's hand segment ends (LHNO/RHNO) twice as far from the wrist centre as the
        # hand point (to < 0.1 mm in the three vendor files)
        wrist = self(f"wrist_{side}")
        return wrist + 2.0 * (self(f"hand_{side}") - wrist)

    def _head_centre(self):
        return np.mean([self.marker(m) for m in ("LFHD", "RFHD", "LBHD", "RBHD")], axis=0)

    def _head_front(self):
        return 0.5 * (self.marker("LFHD") + self.marker("RFHD"))


_UNSIDED = {"LASI", "RASI", "LPSI", "RPSI", "C7", "CLAV", "T10", "STRN", "LFHD", "RFHD", "LBHD",
             "RBHD"}
#: the markers each point needs (directly or through the points it is built on)
_LEGS = ["LASI", "RASI", "LPSI", "RPSI"]
POINT_MARKERS = {
    "pelvis_origin": _LEGS, "hip": _LEGS, "hip_mid": _LEGS, "l5": _LEGS,
    "knee": [*_LEGS, "THI", "KNE"], "ankle": [*_LEGS, "THI", "KNE", "TIB", "ANK"], "toe": ["TOE"],
    "c7": ["C7", "CLAV", "T10", "STRN"], "thorax_origin": ["C7", "CLAV", "T10", "STRN"],
    "thorax_com": [*_LEGS, "C7", "CLAV", "T10", "STRN"],
    "shoulder": ["C7", "CLAV", "T10", "STRN", "SHO"],
    "elbow": ["C7", "CLAV", "T10", "STRN", "SHO", "ELB", "WRA", "WRB"],
    "wrist": ["C7", "CLAV", "T10", "STRN", "SHO", "ELB", "WRA", "WRB"],
    "hand": ["C7", "CLAV", "T10", "STRN", "SHO", "ELB", "WRA", "WRB", "FIN"],
    "hand_end": ["C7", "CLAV", "T10", "STRN", "SHO", "ELB", "WRA", "WRB", "FIN"],
    "head_centre": ["LFHD", "RFHD", "LBHD", "RBHD"], "head_front": ["LFHD", "RFHD"],
}


#: the points that exist once per side (``<point>_left``, ``<point>_right``)
SIDED_POINTS = {"hip", "knee", "ankle", "toe", "shoulder", "elbow", "wrist", "hand", "hand_end"}


def point_markers(name: str) -> list[str]:
    """The marker labels Plug-in Gait point ``name`` needs (KeyError for an unknown point)."""
    base, side = (name.rsplit("_", 1) + [""])[:2]
    if side in SIDES and base in SIDED_POINTS:
        return [m if m in _UNSIDED else SIDES[side] + m for m in POINT_MARKERS[base]]
    if name in SIDED_POINTS:
        raise KeyError(f"Plug-in Gait point '{name}' needs a side (_left or _right)")
    if name not in POINT_MARKERS:
        raise KeyError(f"'{name}' is not a Plug-in Gait point (one of "
                       f"{', '.join(sorted(POINT_MARKERS))}, sided ones with _left/_right)")
    return list(POINT_MARKERS[name])
