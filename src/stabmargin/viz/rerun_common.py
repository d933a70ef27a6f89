"""Rerun recordings (.rrd) of trials and FSR solutions — shared machinery.

Public entry points:

- :func:`stabmargin.recording_trial.write_trial_recording` (re-exported here),
- :func:`stabmargin.recording_fsr.write_fsr_recording` (re-exported here),
- :func:`verify_rrd`.

All time-varying data go through ``rr.send_columns`` (one call per entity for the
whole trial); ``rr.log`` is used only for static data (labels, colours, curves).
Missing samples (NaN) become *empty* rows, not omitted rows: an omitted row would
let the viewer's latest-at query keep showing the last valid position, and a
zero would draw the marker at the lab origin.

Opening a file: ``rerun file.rrd`` (desktop viewer) or
``rerun --web-viewer file.rrd`` (browser).
"""
from __future__ import annotations

import subprocess
import sys
import uuid
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

# One palette for all per-model items, so that a model keeps its colour across
# the 3D view and the MoS plots (RGB, 0-255).
PALETTE = [(230, 25, 75), (60, 180, 75), (0, 130, 200), (245, 130, 48),
           (145, 30, 180), (70, 240, 240), (240, 50, 230), (128, 128, 0)]


def model_color(i: int) -> tuple[int, int, int]:
    """Colour of the ``i``-th model (cycles through :data:`PALETTE`)."""
    return PALETTE[i % len(PALETTE)]


def rerun_executable() -> Path:
    """The ``rerun`` CLI installed next to the running interpreter."""
    exe = Path(sys.executable).with_name("rerun.exe" if sys.platform == "win32" else "rerun")
    if not exe.exists():
        raise FileNotFoundError(f"rerun CLI not found next to {sys.executable}")
    return exe


def verify_rrd(*paths: str | Path) -> None:
    """Check that .rrd files load in this Rerun version (one ``rerun rrd verify`` for all).

    Parameters
    ----------
    *paths : str or Path
        The .rrd files.

    Raises
    ------
    RuntimeError
        If the verifier exits non-zero; the message holds its stdout and stderr.
    """
    if not paths:
        raise ValueError("verify_rrd: no file given")
    proc = subprocess.run([str(rerun_executable()), "rrd", "verify", *map(str, paths)],
                          capture_output=True, text=True, timeout=600)
    if proc.returncode != 0:
        raise RuntimeError(f"rerun rrd verify failed for {', '.join(map(str, paths))} "
                           f"(exit {proc.returncode}):\n"
                           f"{proc.stdout}\n{proc.stderr}")


@contextmanager
def atomic_recording(path: str | Path, *, application_id: str, blueprint,
                     recording_id: str | None = None, name: str | None = None
                     ) -> Iterator[rr.RecordingStream]:
    """Yield a recording stream saving to ``<path>.part``, renamed to ``path`` on success.

    On any exception the partial file is removed and the exception re-raised, so a
    pipeline never sees a truncated .rrd under the final name.

    Parameters
    ----------
    path : str or Path
        Final file name; must end in ``.rrd``.
    application_id : str
        Rerun application id. Trials and FSR files use different ids because the
        viewer remembers one active blueprint per application id.
    blueprint : rerun.blueprint.Blueprint
        Default layout stored in the file.
    recording_id : str, optional
        Stable id (e.g. the trial id); a random UUID if None.
    name : str, optional
        Recording name shown in the viewer; defaults to the file stem.
    """
    path = Path(path)
    if path.suffix != ".rrd":
        raise ValueError(f"recording path must end in .rrd: {path}")
    part = path.with_suffix(".rrd.part")
    path.parent.mkdir(parents=True, exist_ok=True)
    rec = rr.RecordingStream(application_id, recording_id=recording_id or str(uuid.uuid4()))
    try:
        rec.save(part, default_blueprint=blueprint)
        rec.send_recording_name(name or path.stem)
        yield rec
        rec.flush()
        rec.disconnect()  # writes the footer and closes the file before the rename
        part.replace(path)
    except BaseException:
        rec.disconnect()
        part.unlink(missing_ok=True)
        raise


def time_columns(frames: np.ndarray | None, time_s: np.ndarray,
                 mask: np.ndarray | None = None) -> list[rr.TimeColumn]:
    """Index columns: ``frame`` (sequence, if given) and ``time_s`` (duration, seconds)."""
    sel = slice(None) if mask is None else mask
    cols = [rr.TimeColumn("time_s", duration=np.asarray(time_s, float)[sel])]
    if frames is not None:
        cols.insert(0, rr.TimeColumn("frame", sequence=np.asarray(frames, np.int64)[sel]))
    return cols


def entity_part(name) -> str:
    """``name`` escaped for use as one part of a rerun entity path."""
    return rr.escape_entity_path_part(str(name))


def checked_shape(what: str, a, n: int | None, tail: tuple[int, ...]) -> np.ndarray:
    """``a`` as float; ValueError naming ``what`` unless its shape is (n, *tail).

    ``n`` None, or -1 in ``tail``: any length on that axis.
    """
    a = np.asarray(a, float)
    ok = a.ndim == 1 + len(tail) and (n is None or a.shape[0] == n) and all(
        t in (-1, s) for t, s in zip(tail, a.shape[1:]))
    if not ok:
        want = ", ".join(str(t) if t is not None and t >= 0 else "k" for t in (n, *tail))
        raise ValueError(f"{what}: shape {a.shape}, expected ({want})")
    return a


def valid_rows(a: np.ndarray) -> np.ndarray:
    """True where a row (all trailing axes) is finite (no NaN, no inf); shape ``a.shape[:1]``."""
    return np.isfinite(a.reshape(a.shape[0], -1)).all(axis=1)


def send_points(rec: rr.RecordingStream, entity: str, index: list[rr.TimeColumn],
                xyz: np.ndarray) -> None:
    """Send one moving point, shape (n, 3); non-finite frames become empty rows."""
    ok = valid_rows(xyz)
    cols = rr.Points3D.columns(positions=xyz[ok]).partition(ok.astype(np.int32))
    rr.send_columns(entity, indexes=index, columns=cols, recording=rec, strict=True)


def send_arrows(rec: rr.RecordingStream, entity: str, index: list[rr.TimeColumn],
                origins: np.ndarray, vectors: np.ndarray) -> None:
    """Send one moving arrow from ``origins`` along ``vectors`` (each (n, 3)); a frame with a
    non-finite origin or vector becomes an empty row (nothing drawn)."""
    ok = valid_rows(np.stack([origins, vectors], axis=1))
    cols = rr.Arrows3D.columns(origins=origins[ok], vectors=vectors[ok]).partition(
        ok.astype(np.int32))
    rr.send_columns(entity, indexes=index, columns=cols, recording=rec, strict=True)


def send_strips(rec: rr.RecordingStream, entity: str, index: list[rr.TimeColumn],
                strips: list[np.ndarray | None]) -> None:
    """Send one line strip per frame (each (k, 3), or None for nothing drawn)."""
    present = [s for s in strips if s is not None]
    lengths = np.array([s is not None for s in strips], np.int32)
    cols = rr.LineStrips3D.columns(strips=present).partition(lengths)
    rr.send_columns(entity, indexes=index, columns=cols, recording=rec, strict=True)


def send_segment(rec: rr.RecordingStream, entity: str, index: list[rr.TimeColumn],
                 a: np.ndarray, b: np.ndarray) -> None:
    """Send a moving straight segment from ``a`` to ``b`` (each (n, 3)); NaN ends hide it."""
    ab = np.stack([a, b], axis=1)
    ok = valid_rows(ab)
    cols = rr.LineStrips3D.columns(strips=ab[ok]).partition(ok.astype(np.int32))
    rr.send_columns(entity, indexes=index, columns=cols, recording=rec, strict=True)


def send_scalars(rec: rr.RecordingStream, entity: str, frames: np.ndarray | None,
                 time_s: np.ndarray, values: np.ndarray) -> None:
    """Send a scalar series; NaN samples are dropped (the plot bridges the gap)."""
    values = np.asarray(values, float)
    ok = np.isfinite(values)
    rr.send_columns(entity, indexes=time_columns(frames, time_s, ok),
                    columns=rr.Scalars.columns(scalars=values[ok]), recording=rec, strict=True)


def split_on_nan(xyz: np.ndarray) -> list[np.ndarray]:
    """Split a polyline (m, 3) at NaN rows into runs of at least two vertices."""
    ok = valid_rows(xyz)
    edges = np.flatnonzero(np.diff(np.r_[0, ok.astype(np.int8), 0]))
    return [xyz[s:e] for s, e in zip(edges[::2], edges[1::2]) if e - s >= 2]


def closed_polygons(poly_m: np.ndarray) -> list[np.ndarray | None]:
    """Per frame, the valid vertices of (n, k, 3) closed back onto the first (None if < 3)."""
    strips: list[np.ndarray | None] = []
    for frame in poly_m:
        v = frame[valid_rows(frame)]
        strips.append(np.vstack([v, v[:1]]) if len(v) >= 3 else None)
    return strips


def frontal_points(y: np.ndarray, z: np.ndarray) -> np.ndarray:
    """Frontal-plane coordinates (n,) and (n,) -> 3D points (n, 3) at x = 0."""
    y, z = np.broadcast_arrays(np.asarray(y, float), np.asarray(z, float))
    return np.column_stack([np.zeros(y.shape[0]), y, z])


def front_eye(points: np.ndarray) -> rrb.EyeControls3D:
    """Camera on +x looking at the centre of ``points`` (m, 3), far enough to see them all."""
    finite = points[np.isfinite(points).all(axis=1)]
    centre = finite.mean(axis=0) if len(finite) else np.zeros(3)
    extent = float(np.ptp(finite, axis=0).max()) if len(finite) else 1.0
    return rrb.EyeControls3D(position=centre + [2.0 * max(extent, 1e-3), 0, 0],
                             look_target=centre, eye_up=(0, 0, 1))
