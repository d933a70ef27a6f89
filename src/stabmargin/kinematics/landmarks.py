"""Anatomical landmarks from marker sets defined in YAML.

A marker set maps every landmark the segment models need to the markers of a file. A landmark is
one of:

``marker: LABEL``
    a physical marker;
``midpoint: [A, B]`` / ``mean: [A, B, ...]``
    the mean of other landmarks or markers;
``alternatives: [def, def, ...]``
    the first definition whose markers are all in the file (e.g. either head diagonal);
``offset: {from: A, toward: B, distance_m: d}``
    the point ``d`` metres from A along the unit vector A→B (e.g. a joint centre medial to a
    lateral marker);
``cluster: {markers: [A, B, C], calibration_marker: M}``
    a point fixed in the frame of a rigid marker cluster; its local coordinates are the mean of
    marker M in that frame over a static trial (digitised landmark);
``hip_joint_centre: {side: left|right}``
    Harrington et al. (2007, J Biomech 40:595–602) regression from LASI/RASI/LPSI/RPSI:
    in the pelvis frame (origin mid-ASIS), x = −0.24·PD − 9.9 mm, y = −0.30·PW − 10.9 mm,
    z = ±(0.33·PW + 7.3) mm, PD = ASIS–PSIS depth, PW = inter-ASIS width;
``plugin_gait: POINT``
    a Vicon Plug-in Gait joint centre or segment point (``kinematics.plugin_gait``: Davis hip,
    chord-function knee, ankle, elbow, wrist and hand centres, L5, C7, ...), from the markers
    and the subject's measurements (``LandmarkResolver(subject=...)``: leg lengths, knee and
    ankle widths, marker diameter, ...).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import yaml

from stabmargin.kinematics.plugin_gait import PluginGaitPoints, SubjectMeasurementError, point_markers
from stabmargin.markers import MarkerData


class MarkerSetError(ValueError):
    """A landmark cannot be computed from a file (names the file and the missing markers)."""


@dataclass
class MarkerSet:
    name: str
    landmarks: dict[str, dict]
    bos: dict[str, list[str]]
    platform: list[str] = field(default_factory=list)
    trochanters: list[str] = field(default_factory=list)
    xiphoid: str | None = None
    lateral_boundary: dict[str, str] = field(default_factory=dict)
    description: str = ""

    @classmethod
    def from_yaml(cls, path: str | Path) -> "MarkerSet":
        spec = yaml.safe_load(Path(path).read_text())
        return cls(name=spec["name"], landmarks=spec["landmarks"], bos=spec.get("bos", {}),
                   platform=spec.get("platform", []), trochanters=spec.get("trochanters", []),
                   xiphoid=spec.get("xiphoid"), lateral_boundary=spec.get("lateral_boundary", {}),
                   description=spec.get("description", ""))

    def referenced_markers(self) -> list[str]:
        """Every physical marker label the set refers to (landmarks, BoS, platform, ...)."""
        found: list[str] = []

        def walk(node):
            if isinstance(node, str):
                if node not in self.landmarks and node not in found:
                    found.append(node)
            elif isinstance(node, dict):
                if "hip_joint_centre" in node:
                    walk(["LASI", "RASI", "LPSI", "RPSI"])
                if "plugin_gait" in node:
                    walk(point_markers(node["plugin_gait"]))
                for key, value in node.items():
                    if key not in ("side", "distance_m", "hip_joint_centre", "plugin_gait"):
                        walk(value)
            elif isinstance(node, list):
                for item in node:
                    walk(item)

        walk(list(self.landmarks.values()))
        walk([*self.bos.values(), self.platform, self.trochanters, self.xiphoid or [],
              list(self.lateral_boundary.values())])
        return found

    def unresolved(self, labels, static: bool = False) -> dict[str, list[str]]:
        """Landmarks the labels of a file cannot give, each with the marker labels it lacks.

        Parameters
        ----------
        labels : marker-set labels of a file (after ``io.labels``).
        static : a static trial, which must also hold each cluster's calibration marker.

        Returns
        -------
        dict landmark -> missing marker labels (for ``alternatives``, those of the definition
        that lacks fewest), in the marker set's order; empty when every landmark resolves.
        Mirrors :class:`LandmarkResolver`, which reads the data; this reads labels only, so a
        whole cohort is checked before any job runs.
        """
        have = set(labels)
        out = {}
        for name in self.landmarks:
            missing = self._missing(name, have, static, ())
            if missing:
                out[name] = missing
        return out

    def _missing(self, node, have: set, static: bool, stack: tuple) -> list[str]:
        if isinstance(node, str):
            if node in self.landmarks and node not in stack:
                return self._missing(self.landmarks[node], have, static, (*stack, node))
            return [] if node in have else [node]
        parts: list = []
        if "marker" in node:
            parts = [node["marker"]] if node["marker"] not in have else []
            return parts
        if "alternatives" in node:
            options = [self._missing(alt, have, static, stack) for alt in node["alternatives"]]
            return min(options, key=len) if options else []
        if "midpoint" in node or "mean" in node:
            parts = list(node.get("midpoint", node.get("mean")))
        elif "offset" in node:
            parts = [node["offset"]["from"], node["offset"]["toward"]]
        elif "hip_joint_centre" in node:
            parts = ["LASI", "RASI", "LPSI", "RPSI"]
        elif "plugin_gait" in node:
            parts = point_markers(node["plugin_gait"])
        elif "cluster" in node:
            c = node["cluster"]
            parts = [*c["markers"], *([c["calibration_marker"]] if static else [])]
        found: list[str] = []
        for part in parts:
            found += [m for m in self._missing(part, have, static, stack) if m not in found]
        return found

    def feet_without_markers(self, labels) -> list[str]:
        """Feet (``bos`` sides) none of whose base-of-support markers is among ``labels``."""
        have = set(labels)
        return [side for side, markers in self.bos.items() if not have.intersection(markers)]

    def optional_missing(self, labels) -> dict[str, list[str]]:
        """Base-of-support, platform and lateral-boundary markers not among ``labels``: the
        analysis uses those present, so these are notes, not errors."""
        have = set(labels)
        groups = {**{f"bos {side}": list(m) for side, m in self.bos.items()},
                  "platform": list(self.platform),
                  **{f"lateral boundary {side}": [m] for side, m in self.lateral_boundary.items()}}
        return {k: [m for m in v if m not in have] for k, v in groups.items()
                if any(m not in have for m in v)}

    def cluster_definitions(self) -> dict[str, dict]:
        """Landmarks defined in a cluster frame (need a static-trial calibration)."""
        return {k: v["cluster"] for k, v in self.landmarks.items() if "cluster" in v}


def cluster_frame(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Orthonormal frames of a three-marker cluster, origin at ``a``.

    Returns origin (n, 3) and rotation matrices (n, 3, 3) whose columns are the local axes
    (x along a→b, z normal to the plane abc, y = z × x) in lab coordinates.
    """
    x = b - a
    x /= np.linalg.norm(x, axis=-1, keepdims=True)
    z = np.cross(x, c - a)
    z /= np.linalg.norm(z, axis=-1, keepdims=True)
    y = np.cross(z, x)
    return a, np.stack([x, y, z], axis=-1)


def harrington_hip_centres(lasi, rasi, lpsi, rpsi) -> tuple[np.ndarray, np.ndarray]:
    """Left and right hip joint centres (n, 3) in metres by Harrington et al. (2007)."""
    origin = 0.5 * (lasi + rasi)
    mid_psis = 0.5 * (lpsi + rpsi)
    width_mm = 1000 * np.linalg.norm(lasi - rasi, axis=-1, keepdims=True)
    depth_mm = 1000 * np.linalg.norm(origin - mid_psis, axis=-1, keepdims=True)
    left = (lasi - rasi) / (width_mm / 1000)
    forward = origin - mid_psis
    forward -= np.sum(forward * left, axis=-1, keepdims=True) * left
    forward /= np.linalg.norm(forward, axis=-1, keepdims=True)
    up = np.cross(forward, left)
    ap = (-0.24 * depth_mm - 9.9) / 1000
    vertical = (-0.30 * width_mm - 10.9) / 1000
    lateral = (0.33 * width_mm + 7.3) / 1000
    base = origin + ap * forward + vertical * up
    return base + lateral * left, base - lateral * left


class LandmarkResolver:
    """Computes landmarks of one trial, caching each, with errors that name file and markers."""

    def __init__(self, markerset: MarkerSet, data: MarkerData, calibration: dict | None = None,
                 subject: dict | None = None):
        """``subject``: the participant's measurements in SI (``kinematics.plugin_gait``), for
        ``plugin_gait`` landmarks."""
        self.markerset, self.data = markerset, data
        self.calibration = calibration or {}
        self.subject = dict(subject or {})
        self._cache: dict[str, np.ndarray] = {}
        self._plugin_gait: PluginGaitPoints | None = None

    def __call__(self, name: str) -> np.ndarray:
        if name not in self._cache:
            if name in self.markerset.landmarks:
                self._cache[name] = self._evaluate(self.markerset.landmarks[name], name)
            elif self.data.has(name):
                self._cache[name] = self.data.marker(name)
            else:
                raise MarkerSetError(f"{self.data.source}: landmark or marker '{name}' is not in the "
                                     f"file nor defined by marker set '{self.markerset.name}'")
        return self._cache[name]

    def _evaluate(self, d: dict, name: str) -> np.ndarray:
        if isinstance(d, str):
            return self(d)
        if "marker" in d:
            if not self.data.has(d["marker"]):
                raise MarkerSetError(f"{self.data.source}: marker '{d['marker']}' (landmark '{name}') "
                                     "is not in the file")
            return self.data.marker(d["marker"])
        if "midpoint" in d or "mean" in d:
            return np.mean([self(p) for p in d.get("midpoint", d.get("mean"))], axis=0)
        if "alternatives" in d:
            for alt in d["alternatives"]:
                try:  # evaluated once: the first definition whose markers are all present
                    return self._evaluate(alt, name)
                except MarkerSetError:
                    continue
            raise MarkerSetError(f"{self.data.source}: none of the definitions of landmark '{name}' "
                                 f"has its markers in the file: {d['alternatives']}")
        if "offset" in d:
            o = d["offset"]
            start, target = self(o["from"]), self(o["toward"])
            direction = target - start
            direction /= np.linalg.norm(direction, axis=-1, keepdims=True)
            return start + o["distance_m"] * direction
        if "hip_joint_centre" in d:
            left, right = harrington_hip_centres(*(self(m) for m in ("LASI", "RASI", "LPSI", "RPSI")))
            return left if d["hip_joint_centre"]["side"] == "left" else right
        if "cluster" in d:
            return self._cluster_point(d["cluster"], name)
        if "plugin_gait" in d:
            if self._plugin_gait is None:
                self._plugin_gait = PluginGaitPoints(self, self.subject, self.data.source)
            try:
                return self._plugin_gait(d["plugin_gait"])
            except SubjectMeasurementError as exc:
                raise MarkerSetError(f"{exc} (landmark '{name}')") from None
            except KeyError as exc:  # a marker the point needs, or an unknown point
                raise MarkerSetError(f"{self.data.source}: landmark '{name}': "
                                     f"{str(exc).strip(chr(39))}") from None
        raise MarkerSetError(f"marker set '{self.markerset.name}': landmark '{name}' has an unknown "
                             f"definition {d}")

    def _cluster_point(self, c: dict, name: str) -> np.ndarray:
        if name not in self.calibration:
            if self.data.has(c["calibration_marker"]):
                return self.data.marker(c["calibration_marker"])
            raise MarkerSetError(f"{self.data.source}: landmark '{name}' needs a static-trial "
                                 f"calibration of marker '{c['calibration_marker']}' in cluster "
                                 f"{c['markers']}, and none was given")
        origin, rot = cluster_frame(*(self(m) for m in c["markers"]))
        return origin + np.einsum("nij,j->ni", rot, self.calibration[name])


def calibrate_clusters(markerset: MarkerSet, static: MarkerData) -> dict[str, np.ndarray]:
    """Local coordinates (3,) of every cluster-defined landmark, averaged over a static trial."""
    resolver = LandmarkResolver(markerset, static)
    local = {}
    for name, c in markerset.cluster_definitions().items():
        origin, rot = cluster_frame(*(resolver(m) for m in c["markers"]))
        point = resolver(c["calibration_marker"])
        coords = np.einsum("nji,nj->ni", rot, point - origin)
        if np.isnan(coords).all():
            raise MarkerSetError(f"{static.source}: cannot calibrate landmark '{name}': cluster "
                                 f"{c['markers']} and '{c['calibration_marker']}' never seen together")
        local[name] = np.nanmean(coords, axis=0)
    return local
