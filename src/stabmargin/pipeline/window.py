"""The analysis window of a perturbation trial: its onset and its end, and where each came from.

Precedence (issue 18): the trial sheet's ``onset_frame``/``end_frame`` (C3D frame numbers), then
the file's EVENT group (``io.c3d_events``) as ``stability.events`` names it, then the onset
detected from the platform markers and a window of ``stability.window_s`` clipped to the trial.
"""
from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from stabmargin.io.c3d_events import describe_events, find_event
from stabmargin.stability import events as ev
from stabmargin.stability import margins as st

if TYPE_CHECKING:  # pipeline.trial imports this module
    from stabmargin.pipeline.trial import Kinematics, TrialSettings


def _missing_note(values: np.ndarray, first_frame: int) -> str:
    """`` (it is missing in N frames, a–b)`` for a series with NaN samples, else empty."""
    missing = np.flatnonzero(np.isnan(values))
    return (f" (it is missing in {missing.size} frames, {first_frame + missing[0]}–"
            f"{first_frame + missing[-1]})" if missing.size else "")


def no_onset_message(kin: Kinematics, settings: TrialSettings, axis: int) -> str:
    """Why no onset was found, in terms a user can check: no platform marker in the file, or how
    fast the platform moved in how long a trial, against the threshold and the filter."""
    src, n, rate = kin.data.source, kin.data.n_frames, kin.data.rate_hz
    if not kin.platform_qc.get("platform_markers_used", 1):
        return (f"{src}: no perturbation onset — the file has none of the marker set's platform "
                "markers, so the platform's motion is unknown; give the onset in the trial sheet "
                "(onset_frame, a C3D frame number) or as a C3D event named by "
                "stability.events.onset")
    speed = np.abs(kin.platform_velocity_m_s[:, axis])
    top = f"{np.nanmax(speed):.3g} m/s" if np.isfinite(speed).any() else "unknown (no samples)"
    return (f"{src}: no perturbation onset — along {st.AXIS_NAMES[axis]} the platform speed peaks "
            f"at {top} and never stays over the threshold {settings.onset_threshold_m_s:g} m/s, "
            f"in the trial's {n} frames ({n / rate:.2f} s; low-pass cut-off "
            f"{settings.cutoff_hz:g} Hz)" + _missing_note(kin.platform_velocity_m_s[:, axis],
                                                        kin.data.first_frame))


def find_onset(kin: Kinematics, settings: TrialSettings, axis: int) -> int | None:
    """Onset sample index from the platform velocity along ``axis`` (None if the platform never
    moves), with the configured threshold, fit band and peak window; an onset that a gap in the
    platform hides is an error naming the file and the frames."""
    rate, first = kin.data.rate_hz, kin.data.first_frame
    try:
        return ev.detect_onset(kin.platform_velocity_m_s[:, axis], settings.onset_threshold_m_s,
                               settings.onset_fit_fractions,
                               peak_window_samples=int(round(settings.onset_peak_window_s * rate)))
    except ev.OnsetGapError as exc:
        a, b = exc.gap
        raise ValueError(f"{kin.data.source}: the platform speed is missing in frames "
                         f"{first + a}–{first + b - 1} (no platform marker seen, or too short a "
                         f"run to filter), in or just before its rise over "
                         f"{settings.onset_threshold_m_s} m/s, and too little of the rise is "
                         "left to fit: the perturbation onset cannot be told") from None


def _sheet_index(kin: Kinematics, frame, what: str) -> int | None:
    """Sample index of a C3D frame number given in the trial sheet (None if not given)."""
    if frame is None or not np.isfinite(frame):
        return None
    first, n = kin.data.first_frame, kin.data.n_frames
    i = int(frame) - first
    if not 0 <= i < n:
        raise ValueError(f"{kin.data.source}: {what} {int(frame)} of the trial sheet is outside "
                         f"the file's frames {first}–{first + n - 1}")
    return i


def _event_index(kin: Kinematics, settings: TrialSettings, what: str,
                 after: int | None = None) -> int:
    """Sample index of the C3D event that ``stability.events.<what>`` names (the first after
    sample ``after``, if given). An event asked for and missing is an error naming the file
    and the events it holds, never replaced by the detection."""
    label = getattr(settings, f"event_{what}")
    context = settings.event_context
    first, n = kin.data.first_frame, kin.data.n_frames
    events = kin.data.meta.get("events", [])
    after_frame = None if after is None else first + after
    event = find_event(events, label, context, after_frame)
    if event is None:
        wanted = f"'{label}'" + (f" with context '{context}'" if context else "")
        where = f" after the onset (frame {after_frame})" if after is not None else ""
        raise ValueError(f"{kin.data.source}: stability.events.{what} names the event {wanted} "
                         f"but the file has none{where}; its events: {describe_events(events)}")
    i = event.frame - first
    if not 0 <= i < n:
        raise ValueError(f"{kin.data.source}: event {event.describe()} at {event.time_s:.3f} s "
                         f"is frame {event.frame}, outside the file's frames {first}–"
                         f"{first + n - 1}")
    return i


def analysis_window(kin: Kinematics, settings: TrialSettings, axis: int,
                    onset_frame: float | None = None, end_frame: float | None = None
                    ) -> tuple[int, int, dict]:
    """Onset sample, stop sample (exclusive) and the record of where each came from.

    Precedence: the trial sheet (``onset_frame``/``end_frame``, C3D frame numbers), then the
    file's events named by ``stability.events``, then the onset detected from the platform and
    a window of ``settings.window_s`` clipped to the trial.
    """
    first, n = kin.data.first_frame, kin.data.n_frames
    onset, onset_source = _sheet_index(kin, onset_frame, "onset_frame"), "trial sheet"
    if onset is None and settings.event_onset:
        onset, onset_source = _event_index(kin, settings, "onset"), "c3d_event"
    if onset is None:
        onset, onset_source = find_onset(kin, settings, axis), "platform"
    if onset is None:
        raise ValueError(no_onset_message(kin, settings, axis))
    full = int(round(settings.window_s * kin.data.rate_hz)) + 1
    end, end_source = _sheet_index(kin, end_frame, "end_frame"), "trial sheet"
    if end is not None and end <= onset:
        raise ValueError(f"{kin.data.source}: end_frame {int(end_frame)} of the trial sheet is not "
                         f"after the onset (frame {first + onset})")
    if end is None and settings.event_end:
        end, end_source = _event_index(kin, settings, "end", after=onset), "c3d_event"
    stop = end + 1 if end is not None else min(onset + full, n)
    return onset, stop, {
        "onset_frame": first + onset, "window_end_frame": first + stop - 1,
        "window_complete": end is not None or stop - onset == full,
        "onset_source": onset_source,
        "window_end_source": end_source if end is not None else "stability.window_s"}
