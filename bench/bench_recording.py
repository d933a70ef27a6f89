"""Micro-benchmark: columnar ``rr.send_columns`` vs per-frame ``rr.log`` for the same trial data.

Both variants write the same entities (one moving point per marker, empty where
the marker is missing, plus one MoS scalar series) to an .rrd file on the same
two timelines. Prints wall times and their ratio; no pass/fail.

Usage::

    PYTHONPATH=src python bench/bench_recording.py [--frames 3000] [--markers 40] [--repeat 3]
"""
from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import numpy as np
import rerun as rr

from stabmargin.viz.rerun_common import atomic_recording, send_points, send_scalars, time_columns


def synthetic(n_frames: int, n_markers: int, rate_hz: float = 100.0, seed: int = 0):
    """Markers on circles (n, m, 3) metres with ~2 % missing samples, and a MoS series (n,)."""
    rng = np.random.default_rng(seed)
    t = np.arange(n_frames) / rate_hz
    phase = 2 * np.pi * 0.5 * t[:, None] + rng.uniform(0, 2 * np.pi, n_markers)
    r, z = rng.uniform(0.05, 0.3, n_markers), rng.uniform(0.0, 1.8, n_markers)
    m = np.stack([r * np.cos(phase), r * np.sin(phase), np.broadcast_to(z, phase.shape)], -1)
    m[rng.random((n_frames, n_markers)) < 0.02] = np.nan
    return t, m, 0.05 + 0.01 * np.sin(t)


def columnar(path: Path, t, markers, mos) -> None:
    frames = np.arange(len(t))
    index = time_columns(frames, t)
    with atomic_recording(path, application_id="bench", blueprint=None) as rec:
        for j in range(markers.shape[1]):
            send_points(rec, f"world/markers/m{j}", index, markers[:, j])
        send_scalars(rec, "mos/WFM", frames, t, mos)


def per_frame(path: Path, t, markers, mos) -> None:
    empty = np.empty((0, 3))
    with atomic_recording(path, application_id="bench", blueprint=None) as rec:
        for i, ti in enumerate(t):
            rec.set_time("frame", sequence=i)
            rec.set_time("time_s", duration=float(ti))
            for j in range(markers.shape[1]):
                p = markers[i, j]
                rec.log(f"world/markers/m{j}", rr.Points3D(empty if np.isnan(p).any() else p[None]))
            if np.isfinite(mos[i]):
                rec.log("mos/WFM", rr.Scalars(mos[i]))


def best_of(fn, repeat: int, *args) -> float:
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        fn(*args)
        times.append(time.perf_counter() - start)
    return min(times)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--frames", type=int, default=3000)
    ap.add_argument("--markers", type=int, default=40)
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    t, markers, mos = synthetic(args.frames, args.markers)
    with tempfile.TemporaryDirectory() as tmp:
        col = best_of(columnar, args.repeat, Path(tmp) / "columnar.rrd", t, markers, mos)
        row = best_of(per_frame, args.repeat, Path(tmp) / "per_frame.rrd", t, markers, mos)
        sizes = {p.name: p.stat().st_size for p in Path(tmp).glob("*.rrd")}
    print(f"{args.frames} frames x {args.markers} markers (+1 scalar series), best of {args.repeat}")
    print(f"columnar send_columns : {col:8.3f} s")
    print(f"per-frame rr.log      : {row:8.3f} s")
    print(f"ratio per-frame / columnar: {row / col:.1f}x")
    print("file sizes (bytes):", sizes)


if __name__ == "__main__":
    main()
