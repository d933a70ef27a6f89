"""Per-trial processing time of the tool against (a) the bare ezc3d read of the same file and (b)
the same work done with Kinetics Toolkit, the three timed interleaved in one run.

    python bench/bench_trial.py [FILE ...]

Both sides do, on the original file:

- read: ezc3d parses the file (ours in ``io.c3d.read_c3d``; the Kinetics Toolkit side exactly as
  ``ktk.read_c3d`` does inside, because ``ktk.read_c3d`` cannot select markers and would also
  convert every other point, every analog channel and the force plates); only the markers the
  Plug-in Gait marker set references are kept and scaled to metres; the frame rate is the file's
  POINT:RATE;
- gaps of up to ``max_gap_s`` (0.1 s at that rate) filled by a cubic spline, longer gaps missing;
- a 6 Hz zero-lag Butterworth low-pass (2nd order, forward and backward) of every kept marker;
- the 17 landmarks (head centre, midpoints, Harrington hip centres, offset joint centres);
- the 13 segment CoMs and the whole-body CoM of all four models (WFM, NAr, HTP, CoMp, mass
  fractions renormalised);
- per model: velocity by three-point central difference, xCoM and MoS along AP and ML, xCoM
  relative to the middle of the BoS; BoS bounds along AP and ML from the foot markers.

Ours also checks the file (frames announced in the header, duplicate labels, implausible
coordinates) and builds the gap table; the Kinetics Toolkit side skips that. The Kinetics Toolkit
side uses ``ktk.TimeSeries``, ``TimeSeries.fill_missing_samples(method="cubic")``,
``ktk.filters.butter`` and ``ktk.filters.savgol`` (3 points, 1st degree: the central difference);
the landmark, CoM and MoS arithmetic is NumPy on the TimeSeries' arrays, as Kinetics Toolkit has
no segment model. The two differ only at the edges of gaps (Kinetics Toolkit fills short gaps at
either end of a trial, and filters across gaps after a linear interpolation, where ours filters
each run of samples apart); the printout gives the largest difference of their WFM CoMs.

Each repetition runs the three in a rotated order; the printout gives the median time of each, the
medians of the per-repetition ratios, and the ratio of the two sides' medians with the median read
taken off both (the processing after the read, which the read dominates). Benchmarks print; they
assert nothing.

A second table (issue 19) times the whole per-trial processing of ``process`` with the force
plates: one read of the file for markers and plates (``io.forceplates.read_trial``), the
kinematics above, the plates filtered and resampled with their CoP (``pipeline.forceplates``),
the plates deciding foot contact, and per model the xCoM, MoS along AP/ML and MoS_hull (the
convex hull of the feet in contact), against the bare ``ezc3d.c3d(path)`` read of the same
file, interleaved in the same way.

Targets (issue 2): ours / bare read <= 1.5; Kinetics Toolkit / ours >= 3; (issue 19) ours with
hull and plates / bare read <= 1.5.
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

from stabmargin.io.c3d import UNIT_TO_METRE, read_c3d  # noqa: E402
from stabmargin.kinematics.landmarks import MarkerSet, harrington_hip_centres  # noqa: E402
from stabmargin.kinematics.segments import SegmentModel  # noqa: E402
from stabmargin.config import schema_defaults  # noqa: E402
from stabmargin.io.forceplates import read_trial  # noqa: E402
from stabmargin.pipeline.forceplates import plates_table  # noqa: E402
from stabmargin.pipeline.support import plates_decide_contact  # noqa: E402
from stabmargin.pipeline.trial import TrialSettings, kinematics, model_series  # noqa: E402

MARKERSET = MarkerSet.from_yaml(ROOT / "config/markersets/plugin_gait.yaml")
MODEL = SegmentModel.from_yaml(ROOT / "config/segment_models/winter_variants.yaml")
SETTINGS = TrialSettings()
MARKERS = MARKERSET.referenced_markers()
TROCH_HEIGHT_M = 0.85  # both sides: the CoM does not depend on it, xCoM and MoS do
PLATES = schema_defaults("force_plates")


def ours(path: Path) -> dict:
    kin = kinematics(read_c3d(path, markers=MARKERS), MARKERSET, SETTINGS)
    return model_series(kin, MODEL, SETTINGS, troch_height_m=TROCH_HEIGHT_M)


def ours_with_plates(path: Path) -> dict:
    """The per-trial processing of ``process`` with force plates and MoS_hull (module docstring)."""
    data, plates = read_trial(path, markers=MARKERS)
    kin = kinematics(data, MARKERSET, SETTINGS)
    table, _ = plates_table("trial", plates, data.first_frame, data.n_frames, PLATES, kin.platform_m)
    kin.contact, _ = plates_decide_contact(kin.feet_m, kin.contact, plates, table, PLATES,
                                           kin.platform_m)
    return model_series(kin, MODEL, SETTINGS, troch_height_m=TROCH_HEIGHT_M)


def with_kinetics_toolkit(path: Path) -> dict:
    """The same work with Kinetics Toolkit (see the module docstring). Returns the per-model
    series like :func:`stabmargin.pipeline.trial.model_series` (m, m/s)."""
    import kineticstoolkit as ktk

    reader = ezc3d.c3d(str(path))
    point = reader["parameters"]["POINT"]
    rate_hz = float(point["RATE"]["value"][0])
    scale = UNIT_TO_METRE[str(point["UNITS"]["value"][0]).strip().lower()]
    column = {str(label).strip().split(":")[-1]: j for j, label in enumerate(point["LABELS"]["value"])}
    raw = reader["data"]["points"]
    ts = ktk.TimeSeries(time=np.arange(raw.shape[2]) / rate_hz)
    for m in MARKERS:
        if m in column:  # as ktk.read_c3d builds each point: (n, 4), homogeneous coordinates
            ts.data[m] = np.array([scale, scale, scale, 1] * raw[:, column[m], :].T)
    ts = ts.fill_missing_samples(int(round(SETTINGS.max_gap_s * rate_hz)), method="cubic")
    ts = ktk.filters.butter(ts, SETTINGS.cutoff_hz, order=SETTINGS.filter_order // 2, filtfilt=True)
    p = {k: v[:, :3] for k, v in ts.data.items()}

    def mid(a, b):
        return 0.5 * (p[a] + p[b])

    def toward(a, b, d):
        return p[a] + d * (p[b] - p[a]) / np.linalg.norm(p[b] - p[a], axis=1)[:, None]

    hl, hr = harrington_hip_centres(p["LASI"], p["RASI"], p["LPSI"], p["RPSI"])
    lm = {"head_centre": (p["LFHD"] + p["RFHD"] + p["LBHD"] + p["RBHD"]) / 4,
          "neck": mid("C7", "CLAV"), "thorax_low": mid("T10", "STRN"),
          "pelvis_centre": (p["LASI"] + p["RASI"] + p["LPSI"] + p["RPSI"]) / 4,
          "hip_left": hl, "hip_right": hr, "hip_mid": 0.5 * (hl + hr),
          "shoulder_left": toward("LSHO", "LELB", 0.05), "shoulder_right": toward("RSHO", "RELB", 0.05),
          "elbow_left": toward("LELB", "RELB", 0.035), "elbow_right": toward("RELB", "LELB", 0.035),
          "wrist_left": mid("LWRA", "LWRB"), "wrist_right": mid("RWRA", "RWRB"),
          "knee_left": toward("LKNE", "RKNE", 0.05), "knee_right": toward("RKNE", "LKNE", 0.05),
          "ankle_left": toward("LANK", "RANK", 0.035), "ankle_right": toward("RANK", "LANK", 0.035)}
    seg = {name: lm[s.proximal] + s.com_fraction * (lm[s.distal] - lm[s.proximal])
           for name, s in MODEL.segments.items()}
    feet = np.stack([p[m] for side in MARKERSET.bos.values() for m in side if m in p], axis=1)
    bounds = {ax: (np.nanmin(feet[:, :, ax], axis=1), np.nanmax(feet[:, :, ax], axis=1)) for ax in (0, 1)}
    omega = {0: np.sqrt(SETTINGS.gravity_m_s2 / (SETTINGS.leg_factor_ap * TROCH_HEIGHT_M)),
             1: np.sqrt(SETTINGS.gravity_m_s2 / (SETTINGS.leg_factor_ml * TROCH_HEIGHT_M))}
    out = {}
    for variant in MODEL.variants:
        com = sum(rho * seg[name] for name, rho in MODEL.mass_fractions(variant).items())
        com_ts = ktk.TimeSeries(time=ts.time, data={"com": com})
        vel = ktk.filters.savgol(com_ts, window_length=3, poly_order=1, deriv=1).data["com"]
        series = {"com": com, "vel": vel}
        for ax, name in ((0, "ap"), (1, "ml")):
            xcom = com[:, ax] + vel[:, ax] / omega[ax]
            b_min, b_max = bounds[ax]
            series[f"xcom_{name}"] = xcom
            series[f"mos_{name}"] = np.minimum(b_max - xcom, xcom - b_min)
            series[f"xcom_rel_{name}"] = xcom - 0.5 * (b_min + b_max)
        out[variant] = series
    return out


def agreement(path: Path) -> str:
    """Largest |ours - Kinetics Toolkit| of the WFM CoM where both have it, and the frames where
    only one has it: evidence that the two sides compute the same thing."""
    a, b = ours(path)["WFM"]["com"], with_kinetics_toolkit(path)["WFM"]["com"]
    both = np.isfinite(a).all(axis=1) & np.isfinite(b).all(axis=1)
    only = int((np.isfinite(a).all(axis=1) ^ np.isfinite(b).all(axis=1)).sum())
    return (f"WFM CoM, ours vs KTK: max |difference| {1000 * np.abs(a[both] - b[both]).max():.3g} mm "
            f"over {both.sum()} frames; {only} frame(s) with a CoM on one side only")


def interleaved(fns: dict, repeats: int) -> dict[str, list[float]]:
    """Seconds per call of each function, the order rotated at each repetition so that no side
    always runs first (warm caches) or last."""
    for fn in fns.values():
        fn()  # warm-up: imports, first-call allocations
    names = list(fns)
    times = {n: [] for n in names}
    for rep in range(repeats):
        k = rep % len(names)
        for n in names[k:] + names[:k]:
            t0 = time.perf_counter()
            fns[n]()
            times[n].append(time.perf_counter() - t0)
    return times


def main(files: list[Path], repeats: int = 15) -> None:
    warnings.simplefilter("ignore")  # Kinetics Toolkit warns at every gap it interpolates over
    print(__doc__.split("\n\n")[0].replace("\n", " "))
    print("both sides: ezc3d read, the marker set's markers only, file's POINT:RATE, cubic gap fill "
          "<= 0.1 s, 6 Hz zero-lag Butterworth, 17 landmarks, 13 segment CoMs, WFM/NAr/HTP/CoMp CoM, "
          "velocity, xCoM, BoS, MoS (AP, ML); ours also file checks and the gap table")
    from importlib.metadata import version

    print(f"Kinetics Toolkit {version('kineticstoolkit')}, ezc3d {version('ezc3d')}; {repeats} "
          "repetitions, order rotated; times are medians, ratios medians of the per-repetition "
          "ratios; 'after read' = (KTK - read) / (ours - read) of the medians\n")
    print(f"{'file':32s} {'rate':>6s} {'ezc3d read':>11s} {'ours':>9s} {'KTK':>9s} "
          f"{'ours/read':>10s} {'KTK/ours':>9s} {'after read':>11s}")
    notes = []
    for path in files:
        rate = float(ezc3d.c3d(str(path))["parameters"]["POINT"]["RATE"]["value"][0])
        t = interleaved({"read": lambda: ezc3d.c3d(str(path)), "ours": lambda: ours(path),
                         "ktk": lambda: with_kinetics_toolkit(path)}, repeats)
        med = {k: statistics.median(v) for k, v in t.items()}
        ours_read = statistics.median(o / r for o, r in zip(t["ours"], t["read"]))
        ktk_ours = statistics.median(k / o for k, o in zip(t["ktk"], t["ours"]))
        after_read = (med["ktk"] - med["read"]) / (med["ours"] - med["read"])
        print(f"{path.name:32s} {rate:4.0f}Hz {med['read'] * 1e3:9.1f}ms {med['ours'] * 1e3:7.1f}ms "
              f"{med['ktk'] * 1e3:7.1f}ms {ours_read:10.2f} {ktk_ours:9.2f} {after_read:11.1f}")
        notes.append(f"{path.name}: {agreement(path)}")
    print("targets: ours/read <= 1.5 ; KTK/ours >= 3")
    print("\n".join(notes))
    print("\nwith MoS_hull and force plates (one read for markers and plates, plates filtered, "
          "resampled, CoP, plate-decided contact, MoS AP/ML and MoS_hull per model)")
    print(f"{'file':32s} {'plates':>6s} {'ezc3d read':>11s} {'ours+plates':>12s} {'ratio':>7s}")
    for path in files:
        n_plates = read_trial(path)[1].n_plates
        t = interleaved({"read": lambda: ezc3d.c3d(str(path)),
                         "plates": lambda: ours_with_plates(path)}, repeats)
        med = {k: statistics.median(v) for k, v in t.items()}
        ratio = statistics.median(o / r for o, r in zip(t["plates"], t["read"]))
        print(f"{path.name:32s} {n_plates:6d} {med['read'] * 1e3:9.1f}ms "
              f"{med['plates'] * 1e3:10.1f}ms {ratio:7.2f}")
    print("target: ours+plates/read <= 1.5")


if __name__ == "__main__":
    args = [Path(a) for a in sys.argv[1:]] or [ROOT / "data/real/btk-pig/PiG_Motion-FlatFoot-Full.c3d",
                                               ROOT / "data/real/pycgm/Movement_trial.c3d"]
    main(args)
