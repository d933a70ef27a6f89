"""Subject measurements from the C3D ``PROCESSING`` group (Vicon's subject parameters).

Vicon Nexus writes the subject's anthropometry into every processed C3D file's ``PROCESSING``
group: ``Bodymass`` (kg), ``Height``, ``LLegLength``/``RLegLength``, ``LKneeWidth``/
``RKneeWidth``, ``LAnkleWidth``/``RAnkleWidth``, ``InterAsisDistance``,
``LAsisTrocanterDistance``/``RAsisTrocanterDistance``, ``LShoulderOffset``, ``LElbowWidth``,
``LWristWidth``, ``LHandThickness`` (and the right-side ones), ``MarkerDiameter`` — lengths in
millimetres (the group carries no unit; Vicon's subject parameters are in mm and kg, whatever
``POINT:UNITS`` says). Some writers spell the sides out (``LeftLegLength``, ``RightKneeWidth``);
both spellings are read. Vicon writes 0 for a measurement that was not taken (e.g.
``InterAsisDistance`` 0: measured from the markers), so 0 is read as absent.

The values leave this module in SI units under the names the participant sheet uses
(``mass_kg``, ``height_m``, ``leg_length_left_m``, ...: :data:`PROCESSING_PARAMETERS`).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

#: sheet name -> (PROCESSING parameter names, first found wins; scale to SI)
PROCESSING_PARAMETERS: dict[str, tuple[tuple[str, ...], float]] = {
    "mass_kg": (("Bodymass", "BodyMass"), 1.0),
    "height_m": (("Height",), 1e-3),
    "marker_diameter_m": (("MarkerDiameter",), 1e-3),
    "inter_asis_distance_m": (("InterAsisDistance",), 1e-3),
    **{f"{quantity}_{side}_m": ((f"{s}{name}", f"{side.capitalize()}{name}"), 1e-3)
       for quantity, name in (("leg_length", "LegLength"), ("knee_width", "KneeWidth"),
                              ("ankle_width", "AnkleWidth"),
                              ("asis_trochanter_distance", "AsisTrocanterDistance"),
                              ("shoulder_offset", "ShoulderOffset"), ("elbow_width", "ElbowWidth"),
                              ("wrist_width", "WristWidth"), ("hand_thickness", "HandThickness"))
       for side, s in (("left", "L"), ("right", "R"))},
}


def processing_values(parameters: dict) -> dict[str, float]:
    """Subject measurements (SI) of an ezc3d ``parameters`` mapping's ``PROCESSING`` group:
    sheet name -> value, only those present with a positive finite value (empty without the
    group)."""
    group = parameters.get("PROCESSING", {})
    out = {}
    for name, (keys, scale) in PROCESSING_PARAMETERS.items():
        for key in keys:
            if key in group and isinstance(group[key], dict) and "value" in group[key]:
                values = np.asarray(group[key]["value"]).ravel()
                try:
                    value = float(values[0]) if values.size else np.nan
                except (TypeError, ValueError):  # a text parameter of that name
                    continue
                if np.isfinite(value) and value > 0:
                    out[name] = value * scale
                break
    return out


def read_processing(path: str | Path) -> dict[str, float]:
    """Subject measurements of one C3D file's ``PROCESSING`` group, in SI units.

    Parameters
    ----------
    path : a C3D file.

    Returns
    -------
    dict sheet name (``mass_kg``, ``height_m``, ``leg_length_left_m``, ...) -> value (kg or m),
    only the measurements the file holds with a positive finite value; empty when the file has
    no ``PROCESSING`` group (not an error: the participant sheet must then give what is needed).
    ``io.c3d.read_c3d`` puts the same into ``MarkerData.meta["processing"]``.

    Raises
    ------
    ValueError
        The file cannot be read as C3D (naming the file).
    """
    import ezc3d

    path = Path(path)
    try:
        params = ezc3d.c3d(str(path))["parameters"]
    except Exception as exc:  # ezc3d raises C++ errors of several types
        raise ValueError(f"{path}: unreadable C3D ({str(exc).strip() or type(exc).__name__})") from None
    return processing_values(params)
