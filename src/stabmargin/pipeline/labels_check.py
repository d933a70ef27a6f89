"""Trials checked against the marker set from their labels alone (``validate``, ``inspect``).

Both read header and parameters only (``io.c3d_header``), through the label rules every stage
uses (``io.labels``), so what they report is what ``process`` will find.
"""
from __future__ import annotations

import difflib

import numpy as np
import pandas as pd

from stabmargin.io.c3d import C3DReadError
from stabmargin.io.c3d_events import describe_events, find_event
from stabmargin.io.c3d_header import C3DSummary, read_c3d_summary
from stabmargin.io.labels import LabelRules
from stabmargin.kinematics.landmarks import MarkerSet


def trial_problems(summary: C3DSummary, markerset: MarkerSet, static: bool = False) -> list[str]:
    """One line per landmark the file cannot give, and per foot without a BoS marker."""
    lines = [f"landmark '{name}' lacks {', '.join(missing)}"
             for name, missing in markerset.unresolved(summary.labels, static).items()]
    lines += [f"no base-of-support marker of the {side} foot ({', '.join(markerset.bos[side])})"
              for side in markerset.feet_without_markers(summary.labels)]
    return lines


def onset_source(summary: C3DSummary, row, markerset: MarkerSet, stability: dict,
                 lateral: bool = False) -> tuple[str | None, list[str]]:
    """Where a trial's perturbation onset will come from (``trial sheet``, ``c3d_event``,
    ``platform``; None for other conditions) and the problems the stages would raise: a named
    event the file lacks, no platform marker for the onset, for ``velocity_frame: platform``
    or, with ``lateral`` (the FSR stages on), for P1/P2 of a large leftward trial."""
    platform = [m for m in markerset.platform if m in summary.labels]
    problems = []
    if lateral and not platform and (row.condition, row.direction, row.magnitude) == (
            "perturbation", "left", "large"):
        problems.append("the lateral analysis (fsr.enabled) takes P1/P2 from the platform's "
                        "motion, and the file has no platform marker: track the platform, or "
                        "set fsr.enabled: false")
    if stability.get("velocity_frame", "platform") == "platform" and not platform:
        problems.append("stability.velocity_frame is 'platform' but the file has no platform "
                        f"marker ({', '.join(markerset.platform) or 'the marker set lists none'})"
                        ": set stability.velocity_frame: lab")
    if row.condition != "perturbation":
        return None, problems
    sheet = getattr(row, "onset_frame", None)
    if sheet is not None and np.isfinite(sheet):
        return "trial sheet", problems
    events = stability.get("events") or {}
    if events.get("onset"):
        if find_event(summary.events, events["onset"], events.get("context")) is None:
            context = f" with context '{events['context']}'" if events.get("context") else ""
            problems.append(f"no event '{events['onset']}'{context} (stability.events.onset); "
                            f"its events: {describe_events(summary.events)}")
        return "c3d_event", problems
    if not platform:
        problems.append("no perturbation onset: the file has no platform marker; give it in "
                        "the trial sheet (onset_frame) or as a C3D event (stability.events.onset)")
    return "platform", problems


def check_trials(trials: pd.DataFrame, markerset: MarkerSet, rules: LabelRules,
                 stability: dict | None = None, lateral: bool = False) -> dict:
    """Check the labels of every trial of ``trials`` (columns participant, trial, path,
    condition, optional onset_frame) against ``markerset``, and with the configuration's
    ``stability`` section where each perturbation onset will come from (:func:`onset_source`;
    ``lateral``: the FSR stages, hence the lateral analysis, will run).

    Returns
    -------
    dict
        ``checked`` (trials checked) and ``onsets`` (source -> number of perturbation trials).

    Raises
    ------
    ValueError
        One message listing every unreadable file, every missing landmark and every onset that
        cannot be had, of every trial.
    """
    problems, onsets = [], {}
    wanted = markerset.referenced_markers()
    for row in trials.itertuples():
        try:
            summary = read_c3d_summary(row.path, rules, wanted)
        except C3DReadError as exc:
            problems.append(f"  {row.participant}/{row.trial}: {exc}")
            continue
        lines = trial_problems(summary, markerset, row.condition == "static")
        if stability is not None:
            source, more = onset_source(summary, row, markerset, stability, lateral)
            lines += more
            if source:
                onsets[source] = onsets.get(source, 0) + 1
        for line in lines:
            problems.append(f"  {row.participant}/{row.trial} ({row.path}): {line}")
    if problems:
        raise ValueError(f"{len(problems)} problem(s) with the trials and marker set "
                         f"'{markerset.name}':\n" + "\n".join(problems))
    return {"checked": len(trials), "onsets": onsets}


def describe(summary: C3DSummary, markerset: MarkerSet | None = None) -> list[str]:
    """Readable lines describing a file (``inspect``), and with a marker set which landmarks
    resolve and, for those that do not, the closest labels of the file."""
    s = summary
    out = [f"{s.path}",
           f"  frames   {s.n_frames} ({s.first_frame}-{s.last_frame}) at {s.rate_hz:g} Hz "
           f"= {s.n_frames / s.rate_hz:.2f} s; units {s.units or '(none)'}",
           f"  subjects {', '.join(s.subjects) or '(none)'}; label prefixes "
           f"{', '.join(repr(p) for p in s.label_prefixes) or '(none)'}"]
    renamed = [c for c in s.channels if c.label != c.original]
    out.append(f"  labels   {len(s.channels)}" + (f" ({len(renamed)} read without their prefix "
                                                  "or renamed)" if renamed else ""))
    out += _wrap([c.label if c.label == c.original else f"{c.label} <- {c.original}"
                  for c in s.channels])
    out.append(f"  events   {len(s.events)}")
    out += [f"    {e.time_s:8.3f} s  frame {e.frame}  {e.label} ({e.context or 'no context'})"
            for e in s.events]
    out.append(f"  force plates {len(s.force_plates)}" + (
        f" (type {', '.join(map(str, s.force_plates))})" if s.force_plates else ""))
    out.append(f"  analog channels {s.analog_channels}" +
               (f" at {s.analog_rate_hz:g} Hz" if s.analog_channels else ""))
    if markerset is not None:
        out += _markerset_lines(s, markerset)
    return out


def _markerset_lines(s: C3DSummary, markerset: MarkerSet) -> list[str]:
    missing = markerset.unresolved(s.labels)
    found = [name for name in markerset.landmarks if name not in missing]
    out = [f"  marker set '{markerset.name}': {len(found)} of {len(markerset.landmarks)} "
           "landmarks resolve"]
    out += _wrap(found, indent="    ok: ")
    for name, labels in missing.items():
        hints = "; ".join(f"{m}: closest {', '.join(difflib.get_close_matches(m, s.labels, 3, 0.5)) or 'none'}"
                          for m in labels)
        out.append(f"    MISSING {name}: lacks {', '.join(labels)} ({hints})")
    for side in markerset.feet_without_markers(s.labels):
        out.append(f"    MISSING base of support, {side} foot: none of {', '.join(markerset.bos[side])}")
    for group, labels in markerset.optional_missing(s.labels).items():
        out.append(f"    note: {group} marker(s) {', '.join(labels)} absent (those present are used)")
    return out


def _wrap(words: list[str], indent: str = "    ", width: int = 96) -> list[str]:
    lines, line = [], indent
    for w in words:
        if len(line) + len(w) + 1 > width and line.strip():
            lines.append(line.rstrip())
            line = " " * len(indent)
        line += w + " "
    if line.strip():
        lines.append(line.rstrip())
    return lines
