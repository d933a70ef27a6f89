"""The C3D ``EVENT`` group: labelled instants (foot strikes, a perturbation onset) of a trial.

Vendors (Vicon Nexus, Motive, Visual3D, BTK) write an event as ``EVENT:LABELS`` (e.g.
``Foot Strike``, ``Platform Onset``), ``EVENT:CONTEXTS`` (``Left``, ``Right``, ``General``) and
``EVENT:TIMES``, a (minutes, seconds) pair per event counted from the start of the capture: time 0
is frame 1, so a trial cropped to start at frame F has its first sample at (F - 1) / rate. The
frame of an event is therefore ``round(seconds * rate) + 1``, a C3D frame number as the file
numbers its samples (``first_frame`` ... ``last_frame``), the numbering the trial sheet's
``onset_frame``/``end_frame`` use too. (The public Plug-in Gait example,
``data/real/btk-pig/PiG_Motion-FlatFoot-Full.c3d``, frames 148-462, has its foot strikes at
1.53-4.59 s = frames 154-460 under this rule; counted from its first frame they would fall
beyond its last.)
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class C3DEvent:
    """One event of a file.

    Attributes
    ----------
    label : str
        ``EVENT:LABELS`` entry, blanks removed (``"Foot Strike"``).
    context : str
        ``EVENT:CONTEXTS`` entry (``"Left"``; ``""`` if the file has none).
    time_s : float
        Seconds from the start of the capture (frame 1 at 0 s).
    frame : int
        The C3D frame number of the event: ``round(time_s * rate) + 1``.
    """

    label: str
    context: str
    time_s: float
    frame: int

    def describe(self) -> str:
        return f"'{self.label}'" + (f" ({self.context})" if self.context else "")


def _strings(group, name: str) -> list[str]:
    if name not in group:
        return []
    value = group[name]["value"]
    return [str(v).strip() for v in (value if isinstance(value, (list, tuple)) else np.ravel(value))]


def event_seconds(times) -> np.ndarray:
    """Seconds of each event from ``EVENT:TIMES`` as ezc3d reads it: a (2, n) array of
    (minutes, seconds) rows, or a flat array of (minutes, seconds) pairs."""
    times = np.asarray(times, dtype=float)
    if times.ndim == 2 and times.shape[0] == 2:
        return 60.0 * times[0] + times[1]
    flat = times.ravel()
    if flat.size % 2 == 0 and flat.size:
        return 60.0 * flat[0::2] + flat[1::2]
    return flat


def read_events(parameters, rate_hz: float) -> list[C3DEvent]:
    """The events of a file's parameters (as read by ezc3d), sorted by time; empty without an
    ``EVENT`` group. ``EVENT:USED``, where present, limits how many entries are read."""
    if "EVENT" not in parameters:
        return []
    group = parameters["EVENT"]
    labels, contexts = _strings(group, "LABELS"), _strings(group, "CONTEXTS")
    seconds = event_seconds(group["TIMES"]["value"]) if "TIMES" in group else np.zeros(0)
    n = min(len(labels), len(seconds))
    if "USED" in group:
        n = min(n, int(np.ravel(group["USED"]["value"])[0]))
    contexts = contexts + [""] * max(0, n - len(contexts))
    events = [C3DEvent(labels[i], contexts[i], float(seconds[i]),
                       int(round(float(seconds[i]) * rate_hz)) + 1) for i in range(n)]
    return sorted(events, key=lambda e: e.time_s)


def find_event(events: list[C3DEvent], label: str, context: str | None = None,
               after_frame: int | None = None) -> C3DEvent | None:
    """The first event (by time) with ``label`` (and ``context``, if given; both compared
    without regard to case and surrounding blanks) after ``after_frame``, or None."""
    def same(a: str, b: str) -> bool:
        return a.strip().casefold() == b.strip().casefold()

    for e in events:
        if same(e.label, label) and (context is None or same(e.context, context)) and \
                (after_frame is None or e.frame > after_frame):
            return e
    return None


def describe_events(events: list[C3DEvent]) -> str:
    """``'Foot Strike' (Left) at frame 154, ...`` or ``none`` — what a file holds, for errors."""
    if not events:
        return "none (the file has no EVENT group, or it is empty)"
    return ", ".join(f"{e.describe()} at frame {e.frame}" for e in events)
