"""C3D input and output — the only module of the package that imports ezc3d.

Marker data leave this module in SI units (metres) and in the lab convention
(x forward, y left, z up); invalid samples (negative residual or NaN) are NaN.
"""
from __future__ import annotations

import struct
from pathlib import Path

import numpy as np

from stabmargin.io.c3d_events import read_events
from stabmargin.io.labels import LabelError, LabelRules, resolve_channels, subject_lists
from stabmargin.io.processing import processing_values
from stabmargin.io.tables import staged
from stabmargin.markers import MarkerData

UNIT_TO_METRE = {"mm": 1e-3, "cm": 1e-2, "dm": 1e-1, "m": 1.0}
AXES = {"x": 0, "y": 1, "z": 2}


class C3DReadError(ValueError):
    """A C3D file could not be read; the message names the file and the reason."""


def parse_axis_map(axis_map: dict[str, str]) -> np.ndarray:
    """Rotation matrix R (3×3) with ``lab = R @ file`` from a mapping like
    ``{"x": "+y", "y": "-x", "z": "+z"}`` (lab axis -> signed file axis)."""
    rot = np.zeros((3, 3))
    for lab_axis, spec in axis_map.items():
        spec = spec.strip()
        sign = -1.0 if spec.startswith("-") else 1.0
        rot[AXES[lab_axis], AXES[spec.lstrip("+-")]] = sign
    if not np.allclose(rot @ rot.T, np.eye(3)) or np.linalg.det(rot) < 0.5:
        raise ValueError(f"axis map {axis_map} is not a proper rotation (right-handed, one axis each)")
    return rot


def _unit_scale(path: Path, units: str) -> float:
    key = units.strip().lower()
    if key not in UNIT_TO_METRE:
        raise C3DReadError(f"{path}: POINT:UNITS '{units}' is not a length unit this reader knows")
    return UNIT_TO_METRE[key]


#: a coordinate beyond this distance from the lab origin (m) is not a marker on a person
MAX_COORDINATE_M = 50.0


def header_words(path: Path) -> tuple[int, ...] | None:
    """Words 1-9 of the 512-byte C3D header in the file's byte order (parameter pointer/key,
    points, analog samples per frame, first frame, last frame, max gap, scale (2 words), data
    start block), or None if unreadable."""
    try:
        with open(path, "rb") as fh:
            head = fh.read(512)
            fh.seek((head[0] - 1) * 512 + 3)
            processor = fh.read(1)[0] - 83  # 1 Intel, 2 DEC, 3 MIPS (big-endian)
        order = ">" if processor == 3 else "<"
        return struct.unpack(order + "9H", head[0:18])
    except (OSError, IndexError, struct.error):
        return None


def _frames_in_header(path: Path) -> int | None:
    """Number of frames the C3D header announces (words 4-5 of the 512-byte header), or None
    when the header cannot say (over 65535 frames, or an unreadable header). ezc3d adjusts its
    own copy of the header to the data it could read, so a truncated file is found only here."""
    words = header_words(path)
    if words is None:
        return None
    first, last = words[3], words[4]
    if last == 0xFFFF or last < first:
        return None
    return last - first + 1


def analog_samples_in_header(path: str | Path) -> int | None:
    """Analog samples per 3D frame (all channels) the header announces (word 3; 0: the file has
    no analog data, hence no force plates), or None if the header is unreadable."""
    words = header_words(Path(path))
    return None if words is None else words[2]


def open_c3d(path: str | Path):
    """The ezc3d object of a C3D file (header, parameters, points, analogs), read once and handed
    to :func:`markers_from` and :func:`stabmargin.io.forceplates.plates_from`.

    Raises
    ------
    C3DReadError
        One line naming the file and the reason, for a missing or unreadable file.
    """
    import ezc3d

    path = Path(path)
    if not path.is_file():
        raise C3DReadError(f"{path}: file not found")
    try:
        return ezc3d.c3d(str(path))
    except Exception as exc:  # ezc3d raises OSError/RuntimeError/IndexError with C++ messages
        reason = str(exc).replace("\n", " ").strip() or type(exc).__name__
        raise C3DReadError(f"{path}: unreadable C3D ({reason})") from None


def read_c3d(path: str | Path, axis_map: dict[str, str] | None = None,
             strip_prefix: bool = True, markers: list[str] | None = None,
             labels: LabelRules | dict | None = None) -> MarkerData:
    """Read the marker trajectories of a C3D file.

    Parameters
    ----------
    path : path of the C3D file.
    axis_map : lab axis -> signed file axis (default identity).
    strip_prefix : drop the subject prefixes of labels: those the file lists in
        ``SUBJECTS:LABEL_PREFIXES`` and ``Name:`` prefixes (Vicon Nexus style).
    markers : keep only these marker-set labels (those the file has, in this order); default
        all. Selecting before the unit and axis conversion keeps files with many model outputs
        cheap.
    labels : label rules (``io.labels.LabelRules``, or the configuration's ``labels`` section):
        prefix to strip, rename map, subject to read. The returned labels are marker-set labels;
        ``meta["labels_in_file"]`` maps each to the label written in the file.
        ``meta["events"]`` holds the file's EVENT group (``io.c3d_events.C3DEvent``, by time).

    Raises
    ------
    C3DReadError
        One line naming the file and the reason, for any unreadable file.
    """
    return markers_from(open_c3d(path), path, axis_map, strip_prefix, markers, labels)


def markers_from(c3d, path: str | Path, axis_map: dict[str, str] | None = None,
                 strip_prefix: bool = True, markers: list[str] | None = None,
                 labels: LabelRules | dict | None = None) -> MarkerData:
    """The marker trajectories of an ezc3d object read from ``path`` (:func:`open_c3d`); the
    arguments and errors are those of :func:`read_c3d`."""
    path = Path(path)
    try:
        point = c3d["parameters"]["POINT"]
        labels_in_file = [str(s).strip() for s in point["LABELS"]["value"]]
        file_prefixes, subject_names = subject_lists(c3d["parameters"])
        rate_hz = float(np.asarray(point["RATE"]["value"]).ravel()[0])
        units = str(np.asarray(point["UNITS"]["value"]).ravel()[0]) if "UNITS" in point else ""
        raw = np.asarray(c3d["data"]["points"], dtype=float)
        residuals = np.asarray(c3d["data"]["meta_points"]["residuals"], dtype=float)
        first_frame = int(c3d["header"]["points"]["first_frame"]) + 1
        processing = processing_values(c3d["parameters"])  # subject measurements, SI
        events = read_events(c3d["parameters"], rate_hz)
    except C3DReadError:
        raise
    except Exception as exc:  # ezc3d raises OSError/RuntimeError/IndexError with C++ messages
        reason = str(exc).replace("\n", " ").strip() or type(exc).__name__
        raise C3DReadError(f"{path}: unreadable C3D ({reason})") from None
    if not units:
        raise C3DReadError(f"{path}: POINT:UNITS is missing; refusing to guess the unit")
    if raw.ndim != 3 or raw.shape[1] == 0 or raw.shape[2] == 0:
        raise C3DReadError(f"{path}: no marker data (POINT:USED = 0 or no frames)")
    if rate_hz <= 0:
        raise C3DReadError(f"{path}: POINT:RATE {rate_hz} is not positive")
    announced = _frames_in_header(path)
    if announced is not None and raw.shape[2] < announced:
        raise C3DReadError(f"{path}: the header announces {announced} frames but the file holds "
                           f"{raw.shape[2]} (truncated file?)")
    rules = labels if isinstance(labels, LabelRules) else LabelRules.from_config(labels)
    if not strip_prefix:
        rules = LabelRules(rules.prefix, rules.rename, rules.subject, strip_subjects=False)
    try:
        channels = resolve_channels(labels_in_file, file_prefixes, subject_names, rules, markers)
    except LabelError as exc:
        raise C3DReadError(f"{path}: {exc}") from None
    if markers is not None:
        by_label = {c.label: c for c in channels}
        channels = [by_label[m] for m in markers if m in by_label]
    columns = np.array([c.column for c in channels], dtype=int)
    labels = [c.label for c in channels]
    xyz = np.transpose(raw[:3, columns], (2, 1, 0)) * _unit_scale(path, units)
    invalid = np.transpose(residuals[0, columns] < 0, (1, 0)) | np.isnan(xyz).any(axis=2)
    xyz[invalid] = np.nan
    _refuse_implausible(path, xyz, labels, units, first_frame)
    rot = parse_axis_map(axis_map or {"x": "+x", "y": "+y", "z": "+z"})
    if not np.array_equal(rot, np.eye(3)):
        xyz = xyz @ rot.T
    return MarkerData(points_m=xyz, labels=labels, rate_hz=rate_hz, first_frame=first_frame,
                      source=str(path), meta={"units_in_file": units, "events": events,
                                              "labels_in_file":
                                              {c.label: c.original for c in channels},
                                              "processing": processing})


def _refuse_implausible(path: Path, xyz: np.ndarray, labels: list[str], units: str,
                        first_frame: int) -> None:
    """Non-finite coordinates and coordinates farther than MAX_COORDINATE_M from the origin are
    corrupt samples, not missing ones: an error naming the marker and the frames."""
    seen = ~np.isnan(xyz).any(axis=2)  # missing samples are NaN; Inf is not missing
    bad = seen & ~(np.abs(xyz) <= MAX_COORDINATE_M).all(axis=2)
    if not bad.any():
        return
    share = bad.sum() / max(int(seen.sum()), 1)
    if share > 0.5:
        raise C3DReadError(f"{path}: most coordinates lie over {MAX_COORDINATE_M:g} m from the "
                           f"origin with POINT:UNITS '{units}': the unit is probably wrong")
    j = int(np.flatnonzero(bad.any(axis=0))[0])
    frames = np.flatnonzero(bad[:, j]) + first_frame
    more = int(bad.any(axis=0).sum()) - 1
    raise C3DReadError(f"{path}: marker '{labels[j]}' has {len(frames)} corrupt sample(s) "
                       f"(non-finite, or over {MAX_COORDINATE_M:g} m from the origin) at frame(s) "
                       f"{', '.join(map(str, frames[:10]))}" + (" ..." if len(frames) > 10 else "")
                       + (f"; {more} other marker(s) too" if more else ""))


def write_c3d(path: str | Path, points_m: np.ndarray, labels: list[str], rate_hz: float,
              units: str = "mm", first_frame: int = 1) -> None:
    """Write marker trajectories (n_frames, n_markers, 3, metres, lab frame) to a C3D file.

    NaN samples are written as invalid (residual -1). The file is written to a temporary
    name and renamed so that an interrupted write never leaves a partial file.
    """
    import ezc3d

    path = Path(path)
    scale = 1.0 / UNIT_TO_METRE[units]
    n_frames, n_markers, _ = points_m.shape
    c3d = ezc3d.c3d()
    c3d["parameters"]["POINT"]["RATE"]["value"] = [float(rate_hz)]
    c3d["parameters"]["POINT"]["LABELS"]["value"] = list(labels)
    c3d["parameters"]["POINT"]["UNITS"]["value"] = [units]
    data = np.ones((4, n_markers, n_frames))
    data[:3] = np.transpose(points_m, (2, 1, 0)) * scale
    missing = np.isnan(data[:3]).any(axis=0)
    data[:3][:, missing] = 0.0
    residuals = np.zeros((1, n_markers, n_frames))
    residuals[0][missing] = -1.0
    c3d["data"]["points"] = data
    c3d["data"]["meta_points"]["residuals"] = residuals
    c3d["header"]["points"]["first_frame"] = first_frame - 1
    # staged: the temporary name ends with ".c3d" (ezc3d appends it otherwise) and starts with a
    # dot (out of "*.c3d" globs). ezc3d does not report a full disk, so the file is read back
    # before it replaces anything: a short file is an error, never an output.
    with staged(path) as tmp:
        c3d.write(str(tmp))
        frames_read = ezc3d.c3d(str(tmp))["data"]["points"].shape[2]
        if frames_read != n_frames:
            raise OSError(f"{path}: wrote {n_frames} frames but {frames_read} read back "
                          "(disk full?); nothing written")
