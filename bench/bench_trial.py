"""Per-trial processing time against (a) the bare ezc3d read of the same file and (b) the same
steps done with Kinetics Toolkit. Prints ratios measured in this run (medians of repeats).

    python bench/bench_trial.py [FILE ...]

Targets (issue 2): processing / bare read <= 1.5; Kinetics Toolkit / ours >= 3.
"""
from __future__ import annotations

import statistics
import sys
import time
import warnings
from pathlib import Path

import ezc3d
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))

from stabmargin.kinematics.segments import SegmentModel  # noqa: E402
from stabmargin.io.c3d import read_c3d  # noqa: E402
from stabmargin.kinematics.landmarks import MarkerSet  # noqa: E402
from stabmargin.pipeline.trial import TrialSettings, kinematics, model_series  # noqa: E402

MARKERSET = MarkerSet.from_yaml(ROOT / "config/markersets/plugin_gait.yaml")
MODEL = SegmentModel.from_yaml(ROOT / "config/segment_models/winter_variants.yaml")
SETTINGS = TrialSettings()
MARKERS = MARKERSET.referenced_markers()


def median_time(fn, repeats: int) -> float:
    fn()
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def ours(path: Path) -> None:
    kin = kinematics(read_c3d(path, markers=MARKERS), MARKERSET, SETTINGS)
    model_series(kin, MODEL, SETTINGS, troch_height_m=0.85)


def with_kinetics_toolkit(path: Path) -> None:
    """The same steps with Kinetics Toolkit: read, cubic fill, 6 Hz zero-lag Butterworth (2nd order
    twice), landmarks and segment CoMs with TimeSeries arithmetic, WFM CoM, velocity, xCoM, MoS."""
    import kineticstoolkit as ktk

    ts = ktk.read_c3d(str(path), convert_point_unit=True)["Points"]
    ts = ts.get_subset([m for m in MARKERSET.referenced_markers() if m in ts.data])
    ts = ts.fill_missing_samples(int(SETTINGS.max_gap_s * 100), method="cubic")
    ts = ktk.filters.butter(ts, SETTINGS.cutoff_hz, order=2, filtfilt=True)
    p = {k: v[:, :3] for k, v in ts.data.items()}
    mid = lambda a, b: 0.5 * (p[a] + p[b])  # noqa: E731
    toward = lambda a, b, d: p[a] + d * (p[b] - p[a]) / np.linalg.norm(p[b] - p[a], axis=1)[:, None]  # noqa: E731
    from stabmargin.kinematics.landmarks import harrington_hip_centres
    hl, hr = harrington_hip_centres(p["LASI"], p["RASI"], p["LPSI"], p["RPSI"])
    lm = {"head_centre": mid("RFHD", "LBHD"), "neck": mid("C7", "CLAV"), "thorax_low": mid("T10", "STRN"),
          "pelvis_centre": (p["LASI"] + p["RASI"] + p["LPSI"] + p["RPSI"]) / 4, "hip_left": hl,
          "hip_right": hr, "hip_mid": 0.5 * (hl + hr),
          "shoulder_left": toward("LSHO", "LELB", 0.05), "shoulder_right": toward("RSHO", "RELB", 0.05),
          "elbow_left": toward("LELB", "RELB", 0.035), "elbow_right": toward("RELB", "LELB", 0.035),
          "wrist_left": mid("LWRA", "LWRB"), "wrist_right": mid("RWRA", "RWRB"),
          "knee_left": toward("LKNE", "RKNE", 0.05), "knee_right": toward("RKNE", "LKNE", 0.05),
          "ankle_left": toward("LANK", "RANK", 0.035), "ankle_right": toward("RANK", "LANK", 0.035)}
    com = sum(s.mass_fraction * (lm[s.proximal] + s.com_fraction * (lm[s.distal] - lm[s.proximal]))
              for s in MODEL.segments.values())
    com_ts = ktk.TimeSeries(time=ts.time, data={"com": com})
    vel = ktk.filters.deriv(com_ts)
    xcom = com[1:] + vel.data["com"] / np.sqrt(9.81 / (1.34 * 0.85))
    feet = np.stack([p[m] for m in ("LHEE", "LTOE", "LANK", "RHEE", "RTOE", "RANK")], axis=1)
    np.minimum(np.nanmax(feet[1:, :, 1], 1) - xcom[:, 1], xcom[:, 1] - np.nanmin(feet[1:, :, 1], 1))


def readable_by_ktk(path: Path, tmp: Path) -> Path:
    """Kinetics Toolkit 0.17 fails on some EVENT blocks (e.g. BTK's PiG walking trial): bench such a
    file as a markers-only copy (same points, units, rate) so all three methods read the same file."""
    import kineticstoolkit as ktk

    try:
        ktk.read_c3d(str(path), convert_point_unit=True)
        return path
    except Exception:
        from stabmargin.io.c3d import write_c3d

        d = read_c3d(path)
        copy = tmp / f"{path.stem}-markers-only.c3d"
        write_c3d(copy, d.points_m, d.labels, d.rate_hz)
        return copy


def main(files: list[Path], repeats: int = 15) -> None:
    import tempfile

    warnings.simplefilter("ignore")
    tmp = Path(tempfile.mkdtemp())
    files = [readable_by_ktk(f, tmp) for f in files]
    print(f"{'file':42s} {'ezc3d read':>11s} {'ours':>9s} {'KTK':>9s} {'ours/read':>10s} {'KTK/ours':>9s}")
    for path in files:
        bare = median_time(lambda: ezc3d.c3d(str(path)), repeats)
        mine = median_time(lambda: ours(path), repeats)
        ktk_time = median_time(lambda: with_kinetics_toolkit(path), max(3, repeats // 3))
        print(f"{path.name:42s} {bare * 1e3:9.1f}ms {mine * 1e3:7.1f}ms {ktk_time * 1e3:7.1f}ms "
              f"{mine / bare:10.2f} {ktk_time / mine:9.1f}")
    print("targets: ours/read <= 1.5 ; KTK/ours >= 3")


if __name__ == "__main__":
    args = [Path(a) for a in sys.argv[1:]] or [ROOT / "data/real/btk-pig/PiG_Motion-FlatFoot-Full.c3d",
                                               ROOT / "data/real/pycgm/Movement_trial.c3d"]
    main(args)
