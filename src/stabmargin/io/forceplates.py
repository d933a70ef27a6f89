"""Force-plate input: the plates of a C3D file, per plate, in SI units and the lab frame.

The plates come from the same ezc3d read as the markers (:func:`read_trial`: one read of the
file). The plate arithmetic is that of ezc3d's platform module (``ForcePlatforms.cpp``): the
file's FORCE_PLATFORM group (TYPE, CHANNEL, CAL_MATRIX for type 4, ORIGIN, CORNERS) applied to
the analog channels, already scaled to physical units by ANALOG:SCALE/GEN_SCALE/OFFSET. It gives,
for every analog sample, in the file's axes:

- ``force``: the force of the plate on the body (ground reaction force; +z up while loaded);
- ``moment``: its moment about the centre of the plate's working surface (the mean of the
  corners: the transducer moment moved there with ORIGIN);
- ``center_of_pressure``: (-My/Fz, Mx/Fz) in the plate's own frame, back in the file's axes.

For the six-channel plates (types 2 and 4) that arithmetic is done here, in NumPy, with ezc3d's
conventions: ezc3d's Python wrapper hands its result over one sample at a time, which takes
longer than reading the file (about 0.1 s for the two plates of the 3-s BTK walk); a test checks
the result against ezc3d's own extraction. Types 1 and 3 go through ezc3d's module, on the same
object.

Baseline (``FORCE_PLATFORM:ZERO``): the range of 3D frames (1 = the file's first stored frame)
in which the plates are unloaded. When asked and the range is valid, each plate channel's mean
over the range is subtracted before forces and moments are computed (the C3D format's intended
use of the parameter); [0, 0], a range that ends before it starts ([1, 0], what the example
files hold) or one beyond the file's frames is no range, and nothing is subtracted. Type 3 is
linear in its channels, so its forces' and moments' means are subtracted instead (the same
thing); type 1 (CoP channels) is not corrected.

This module converts the units (read from the file, never assumed) and rotates into the lab
frame with the markers' axis map (:func:`stabmargin.io.c3d.parse_axis_map`). Nothing is
filtered or resampled here: that is science (:mod:`stabmargin.kinematics.forceplates`).
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from stabmargin.io.c3d import (UNIT_TO_METRE, C3DReadError, analog_samples_in_header,
                               markers_from, open_c3d, parse_axis_map)
from stabmargin.io.labels import LabelRules
from stabmargin.markers import MarkerData

#: force units the plates may be in (FORCE_PLATFORM:UNITS, default N)
UNIT_TO_NEWTON = {"n": 1.0, "kn": 1e3}
#: plate types whose forces and moments are linear in the channels (a baseline can be removed)
LINEAR_TYPES = (2, 3, 4)


class ForcePlateReadError(C3DReadError):
    """The plates of a C3D file could not be read (the markers may be fine)."""


@dataclass
class ForcePlateData:
    """The force plates of one trial at the analog rate, lab frame, SI units.

    Attributes
    ----------
    forces_n : ndarray, shape (n_samples, n_plates, 3)
        Force of each plate on the body (N).
    moments_nm : ndarray, shape (n_samples, n_plates, 3)
        Its moment about the plate's surface centre (N·m).
    cop_m : ndarray, shape (n_samples, n_plates, 3)
        The centre of pressure (m), unthresholded (where Fz ≈ 0 it is meaningless).
    centre_m : ndarray, shape (n_plates, 3)
        Centre of each plate's working surface (mean of its corners, m).
    corners_m : ndarray, shape (n_plates, 4, 3)
    analog_rate_hz, marker_rate_hz : float
    samples_per_frame : int
        Analog samples per marker frame (the first of them is synchronous with the frame).
    types : list of int
        FORCE_PLATFORM:TYPE of each plate.
    source : str
    zero_frames : (int, int) or None
        The ZERO range subtracted (1-based frames of the file), None if none was.
    zero_note : str
        What was done about the baseline, in words (for the QC table).
    """

    forces_n: np.ndarray
    moments_nm: np.ndarray
    cop_m: np.ndarray
    centre_m: np.ndarray
    corners_m: np.ndarray
    analog_rate_hz: float
    marker_rate_hz: float
    samples_per_frame: int
    types: list
    source: str
    zero_frames: tuple[int, int] | None = None
    zero_note: str = ""

    @property
    def n_plates(self) -> int:
        return self.forces_n.shape[1]


def _scale(table: dict, unit: str, what: str, path: Path) -> float:
    key = unit.strip().lower()
    if key not in table:
        raise ForcePlateReadError(f"{path}: force-plate {what} unit '{unit}' is not one this "
                                  "reader knows")
    return table[key]


def _values(group, name: str) -> np.ndarray | None:
    return np.asarray(group[name]["value"]) if name in group else None


def _channel_units(c3d, channels: np.ndarray) -> list[str]:
    """ANALOG:UNITS of the given 1-based channels ('' when not stated)."""
    analog = c3d["parameters"]["ANALOG"]
    units = [str(u).strip() for u in _values(analog, "UNITS")] if "UNITS" in analog else []
    return [units[c - 1] if 0 < c <= len(units) else "" for c in channels]


def zero_range(c3d, n_frames: int) -> tuple[tuple[int, int] | None, str]:
    """The valid ``FORCE_PLATFORM:ZERO`` range (first, last frame, 1-based) and a note; None
    and the reason if the file gives no usable range (see the module docstring)."""
    value = _values(c3d["parameters"]["FORCE_PLATFORM"], "ZERO")
    if value is None or value.size < 2:
        return None, "not applied: no FORCE_PLATFORM:ZERO"
    a, b = int(value.ravel()[0]), int(value.ravel()[1])
    stated = f"ZERO = [{a}, {b}]"
    if a == 0 and b == 0:
        return None, f"not applied: {stated} (no baseline)"
    first = max(a, 1)  # 0 is read as 1: a C3D file has no frame 0
    if b < first:
        return None, f"not applied: {stated} is no range"
    if b > n_frames:
        return None, f"not applied: {stated} goes beyond the file's {n_frames} frames"
    return (first, b), f"applied: frames {first}-{b} ({stated})"


def _frame_axes(corners: np.ndarray) -> np.ndarray:
    """The plate's axes (3×3, columns x, y, z, file axes) from its corners (4, 3), as ezc3d:
    x along corner 2 -> 1, z = x × (corner 4 -> 1), y = z × x."""
    x = corners[0] - corners[1]
    z = np.cross(x, corners[0] - corners[3])
    y = np.cross(z, x)
    return np.column_stack([v / np.linalg.norm(v) for v in (x, y, z)])


def _six_channel_plate(analogs: np.ndarray, channels: np.ndarray, ptype: int,
                       cal: np.ndarray | None, origin: np.ndarray, corners: np.ndarray,
                       baseline: slice | None) -> tuple[np.ndarray, ...]:
    """Force, moment about the surface centre and CoP (each (3, n), file axes and units) of a
    type 2 or 4 plate from its six channels (forces, then moments about the transducer)."""
    ch = analogs[channels - 1].astype(float)
    if baseline is not None:
        ch = ch - ch[:, baseline].mean(axis=1, keepdims=True)
    if ptype == 4:
        ch = cal @ ch
    f_raw = ch[:3]
    m_raw = ch[3:] + np.cross(f_raw, origin, axis=0)
    axes = _frame_axes(corners)
    with np.errstate(divide="ignore", invalid="ignore"):
        cop_raw = np.stack([-m_raw[1] / f_raw[2], m_raw[0] / f_raw[2], np.zeros_like(f_raw[2])])
    return axes @ f_raw, axes @ m_raw, axes @ cop_raw + corners.mean(axis=0)[:, None]


def _ezc3d_plate(pf, baseline: slice | None, ptype: int) -> tuple[np.ndarray, ...]:
    """Force, moment and CoP (each (3, n)) of a plate computed by ezc3d's module (types 1, 3);
    the baseline of a type-3 plate is removed from its forces and moments (linear)."""
    def stack(vectors):
        return np.column_stack([v.to_array()[:, 0] for v in vectors])
    force, moment, cop = stack(pf.forces()), stack(pf.moments()), stack(pf.CoP())
    if baseline is not None and ptype in LINEAR_TYPES:
        force = force - force[:, baseline].mean(axis=1, keepdims=True)
        moment = moment - moment[:, baseline].mean(axis=1, keepdims=True)
    return force, moment, cop


def no_plates(path, analog_rate_hz: float = 0.0, marker_rate_hz: float = 0.0,
              samples_per_frame: int = 1) -> ForcePlateData:
    """The plates of a file that has none."""
    empty = np.zeros((0, 0, 3))
    return ForcePlateData(empty, empty.copy(), empty.copy(), np.zeros((0, 3)), np.zeros((0, 4, 3)),
                          analog_rate_hz, marker_rate_hz, samples_per_frame, [], str(path))


def plates_from(c3d, path: str | Path, axis_map: dict[str, str] | None = None,
                remove_zero_offset: bool = True) -> ForcePlateData:
    """Every force plate of an ezc3d object read from ``path`` (:func:`stabmargin.io.c3d.open_c3d`).

    Parameters
    ----------
    c3d : the ezc3d object.
    path : its file (for messages).
    axis_map : lab axis -> signed file axis, the one the markers are read with (default identity).
    remove_zero_offset : subtract the baseline of the ``FORCE_PLATFORM:ZERO`` frames where the
        file gives a valid range (module docstring).

    Returns
    -------
    ForcePlateData
        ``n_plates`` is 0 for a file without plates (no FORCE_PLATFORM group, USED = 0, or no
        analog data).

    Raises
    ------
    ForcePlateReadError
        A plate type that cannot be computed, inconsistent plate parameters, or units this reader
        does not know.
    """
    path = Path(path)
    header, params = c3d["header"], c3d["parameters"]
    marker_rate_hz = float(header["points"]["frame_rate"])
    analog_rate_hz = float(header["analogs"]["frame_rate"])
    n_frames = int(c3d["data"]["points"].shape[2])
    per_frame = int(round(analog_rate_hz / marker_rate_hz)) if marker_rate_hz > 0 else 0
    fp = params["FORCE_PLATFORM"] if "FORCE_PLATFORM" in params else {}
    used = _values(fp, "USED") if fp else None
    n_plates = int(used.ravel()[0]) if used is not None and used.size else 0
    if n_plates == 0 or analog_rate_hz <= 0:
        return no_plates(path, analog_rate_hz, marker_rate_hz, max(per_frame, 1))
    analogs = np.asarray(c3d["data"]["analogs"])[0]
    if per_frame < 1 or analogs.shape[1] != per_frame * n_frames:
        raise ForcePlateReadError(f"{path}: {analogs.shape[1]} analog samples for {n_frames} "
                                  f"marker frames at {analog_rate_hz:g}/{marker_rate_hz:g} Hz")
    try:
        types = [int(t) for t in _values(fp, "TYPE").ravel()[:n_plates]]
        corners_all = np.asarray(_values(fp, "CORNERS"), float).reshape(3, 4, -1, order="F")
        origins = np.asarray(_values(fp, "ORIGIN"), float).reshape(3, -1, order="F")
        channel = np.asarray(_values(fp, "CHANNEL"), int)
        channel = channel.reshape(channel.shape[0], -1, order="F")
        cal = _values(fp, "CAL_MATRIX")
        if len(types) < n_plates or corners_all.shape[2] < n_plates or origins.shape[1] < n_plates:
            raise IndexError("TYPE, CORNERS or ORIGIN has fewer entries than USED plates")
    except (TypeError, ValueError, IndexError) as exc:
        raise ForcePlateReadError(f"{path}: FORCE_PLATFORM parameters unreadable ({exc})") from None
    zero, note = zero_range(c3d, n_frames) if remove_zero_offset else (
        None, "off (force_plates.remove_zero_offset: false)")
    baseline = None if zero is None else slice((zero[0] - 1) * per_frame, zero[1] * per_frame)
    length_unit = str(_values(params["POINT"], "UNITS").ravel()[0]) if "UNITS" in params["POINT"] else "m"
    force_unit = str(_values(fp, "UNITS").ravel()[0]) if "UNITS" in fp and _values(fp, "UNITS").size else "N"
    metre = _scale(UNIT_TO_METRE, length_unit, "length", path)
    newton = _scale(UNIT_TO_NEWTON, force_unit, "force", path)
    rot = parse_axis_map(axis_map or {"x": "+x", "y": "+y", "z": "+z"})
    ezc3d_plates = None
    forces, moments, cops, corners = [], [], [], []
    for i, ptype in enumerate(types):
        plate_corners = corners_all[:, :, i].T
        if ptype in (2, 4):
            chans = channel[:6, i]
            if chans.min() < 1 or chans.max() > analogs.shape[0]:
                raise ForcePlateReadError(f"{path}: plate {i + 1}'s FORCE_PLATFORM:CHANNEL "
                                          f"{chans.tolist()} names channels the file lacks")
            _check_moment_units(path, i, _channel_units(c3d, chans[3:6]), force_unit, length_unit)
            origin = origins[:, i] * (-1.0 if origins[2, i] > 0 else 1.0)  # ezc3d: z below
            matrix = None
            if ptype == 4:
                if cal is None or cal.ndim < 3 or cal.shape[2] <= i:
                    raise ForcePlateReadError(f"{path}: plate {i + 1} is of type 4 but "
                                              "FORCE_PLATFORM:CAL_MATRIX does not cover it")
                matrix = np.asarray(cal, float)[:6, :6, i]
            f, m, c = _six_channel_plate(analogs, chans, ptype, matrix, origin, plate_corners,
                                         baseline)
        else:
            if ezc3d_plates is None:
                ezc3d_plates = _ezc3d_platforms(c3d, path)
            f, m, c = _ezc3d_plate(ezc3d_plates[i], baseline, ptype)
        # (3, n) in the file's axes -> (n, 3) in the lab frame: lab = R @ file for every vector
        forces.append(f.T * newton @ rot.T)
        moments.append(m.T * (newton * metre) @ rot.T)
        cops.append(c.T * metre @ rot.T)
        corners.append(plate_corners * metre @ rot.T)
    if zero is not None and any(t not in LINEAR_TYPES for t in types):
        note += "; not on type-1 plates"
    corners = np.array(corners)
    return ForcePlateData(np.stack(forces, 1), np.stack(moments, 1), np.stack(cops, 1),
                          corners.mean(axis=1), corners, analog_rate_hz, marker_rate_hz,
                          per_frame, types, str(path), zero, note)


def _check_moment_units(path: Path, i: int, stated: list[str], force_unit: str,
                        length_unit: str) -> None:
    """The moments are taken in FORCE_PLATFORM:UNITS × POINT:UNITS (ezc3d's convention, as the
    transducer-to-surface shift uses ORIGIN in the point unit); moment channels stated in another
    unit would make that sum inconsistent, so they are refused rather than scaled."""
    expected = (force_unit + length_unit).strip().lower()
    stated = [u for u in stated if u]
    if stated and any(u.lower() != expected for u in stated):
        raise ForcePlateReadError(f"{path}: plate {i + 1}'s moment channels are in {stated}, "
                                  f"but the plate's moments combine as '{force_unit + length_unit}'")


def _ezc3d_platforms(c3d, path: Path):
    import ezc3d

    try:
        return list(ezc3d.ezc3d.ForcePlatforms(c3d.c3d_swig).forcePlatforms())
    except Exception as exc:  # ezc3d raises RuntimeError with C++ messages (e.g. type 5 plates)
        reason = str(exc).replace("\n", " ").strip() or type(exc).__name__
        raise ForcePlateReadError(f"{path}: force plates unreadable ({reason})") from None


def read_force_plates(path: str | Path, axis_map: dict[str, str] | None = None,
                      remove_zero_offset: bool = True) -> ForcePlateData:
    """Every force plate of a C3D file (:func:`plates_from` on a read of the file; a file whose
    header announces no analog data has no plates and is not read)."""
    if analog_samples_in_header(path) == 0 and Path(path).is_file():
        return no_plates(path)
    return plates_from(open_c3d(path), path, axis_map, remove_zero_offset)


def read_trial(path: str | Path, axis_map: dict[str, str] | None = None,
               markers: list[str] | None = None, labels: LabelRules | dict | None = None,
               force_plates: bool = True, remove_zero_offset: bool = True
               ) -> tuple[MarkerData, ForcePlateData | None]:
    """Markers and force plates of a C3D file from one read (``read_c3d``'s arguments).

    ``force_plates`` false: the plates are not read (None). A file without analog data has no
    plates (``n_plates`` 0), found from its header without looking further.
    """
    c3d = open_c3d(path)
    data = markers_from(c3d, path, axis_map, markers=markers, labels=labels)
    if not force_plates:
        return data, None
    return data, plates_from(c3d, path, axis_map, remove_zero_offset)
