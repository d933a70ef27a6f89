"""Copies of C3D trials rewritten the way other capture set-ups export them (issue 18): a subject
prefix on every label announced in SUBJECTS:LABEL_PREFIXES, markers removed (a lab without
platform markers), labels renamed, and an EVENT group — all written by ezc3d, as a vendor's
exporter would, so the package reads them through the same path as a real export."""
from __future__ import annotations

from pathlib import Path

import numpy as np


def vendor_copy(src: str | Path, dst: str | Path, prefix: str = "", subject: str = "",
                drop=lambda label: False, rename: dict | None = None,
                events: list[tuple[str, str, int]] = (), shift_z_m: float = 0.0) -> Path:
    """Write a copy of ``src`` to ``dst``.

    Parameters
    ----------
    prefix, subject : a prefix put before every label and announced in
        SUBJECTS:LABEL_PREFIXES with SUBJECTS:NAMES ``subject`` (none if empty).
    drop : labels (as in ``src``) for which it is true are left out.
    rename : label in ``src`` -> label written (before the prefix).
    events : (label, context, C3D frame number) of each event, written to EVENT:LABELS,
        EVENT:CONTEXTS and EVENT:TIMES as (minutes, seconds) from the start of the capture
        (frame 1 at 0 s), replacing any EVENT group of ``src``.
    shift_z_m : every coordinate moved up by this much (a lab whose origin is not on the floor).
    """
    import ezc3d

    c3d = ezc3d.c3d(str(src))
    point = c3d["parameters"]["POINT"]
    labels = [str(s).strip() for s in point["LABELS"]["value"]]
    keep = [j for j, lab in enumerate(labels) if not drop(lab)]
    new = [prefix + (rename or {}).get(labels[j], labels[j]) for j in keep]
    rate = float(np.ravel(point["RATE"]["value"])[0])
    out = ezc3d.c3d()  # a fresh file: ezc3d rewrites a kept POINT group's sizes inconsistently
    out["parameters"]["POINT"]["RATE"]["value"] = [rate]
    out["parameters"]["POINT"]["LABELS"]["value"] = new
    out["parameters"]["POINT"]["UNITS"]["value"] = list(point["UNITS"]["value"])
    points = np.asarray(c3d["data"]["points"])[:, keep].copy()
    units = str(np.ravel(point["UNITS"]["value"])[0]).strip().lower()
    points[2] += shift_z_m / {"mm": 1e-3, "cm": 1e-2, "m": 1.0}[units]
    out["data"]["points"] = points
    out["data"]["meta_points"]["residuals"] = np.asarray(
        c3d["data"]["meta_points"]["residuals"])[:, keep]
    out["header"]["points"]["first_frame"] = int(c3d["header"]["points"]["first_frame"])
    if prefix:
        out.add_parameter("SUBJECTS", "USED", [1])
        out.add_parameter("SUBJECTS", "NAMES", [subject or prefix.rstrip("_:")])
        out.add_parameter("SUBJECTS", "LABEL_PREFIXES", [prefix])
    if events:
        seconds = [(frame - 1) / rate for _, _, frame in events]
        out.add_parameter("EVENT", "USED", [len(events)])
        out.add_parameter("EVENT", "LABELS", [e[0] for e in events])
        out.add_parameter("EVENT", "CONTEXTS", [e[1] for e in events])
        out.add_parameter("EVENT", "TIMES", np.array([[0.0] * len(events), seconds]))
    dst = Path(dst)
    dst.parent.mkdir(parents=True, exist_ok=True)
    out.write(str(dst))
    return dst
