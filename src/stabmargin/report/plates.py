"""Force plates in the report: the methods paragraph, and panels of the vertical ground reaction
force and the centre of pressure of every plate over each trial's time, from the ``forceplates``
tables ``process`` wrote. Only trials with plates get a panel; a run without plates (the
simulated cohort) gets none, and no section.
"""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # headless: workflow jobs have no display
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402

from stabmargin.io.figures import save_figure  # noqa: E402


def plate_tables(results: Path) -> dict[str, pd.DataFrame]:
    """participant -> its ``forceplates`` rows (participants with at least one row only)."""
    out = {}
    for path in sorted((results / "study1" / "participants").glob("*/forceplates.parquet")):
        table = pd.read_parquet(path)
        if len(table):
            out[path.parent.name] = table
    return out


def trial_rates(results: Path) -> dict[tuple[str, str], float]:
    """(participant, trial) -> marker rate (Hz) from the study QC table."""
    path = results / "study1" / "qc.parquet"
    if not path.is_file():
        return {}
    qc = pd.read_parquet(path, columns=["participant", "trial", "rate_hz"])
    return {(r.participant, r.trial): float(r.rate_hz) for r in qc.itertuples()}


def plate_figure(rows: pd.DataFrame, rate_hz: float, title: str):
    """Vertical GRF (N) and CoP x, y (m) of each plate of one trial against time (s, from the
    trial's first frame); the CoP is undefined (a gap) where the plate is not loaded."""
    fig, axes = plt.subplots(3, 1, figsize=(7.5, 6.0), sharex=True, constrained_layout=True)
    first = rows["frame"].min()
    for plate, g in rows.groupby("plate", sort=True):
        g = g.sort_values("frame")
        t = (g["frame"].to_numpy() - first) / rate_hz
        axes[0].plot(t, g["fz_n"], label=f"plate {plate}")
        axes[1].plot(t, g["cop_x_m"], label=f"plate {plate}")
        axes[2].plot(t, g["cop_y_m"], label=f"plate {plate}")
    axes[0].set_ylabel("vertical GRF (N)")
    axes[1].set_ylabel("CoP x (m)")
    axes[2].set_ylabel("CoP y (m)")
    axes[2].set_xlabel("time from the trial's first frame (s)")
    axes[0].legend(loc="upper right", fontsize="small")
    axes[0].set_title(title)
    for ax in axes:
        ax.grid(alpha=0.3)
    return fig


def plate_panels(results: Path, out: Path) -> list[dict]:
    """One figure per trial with force plates, written to ``out/assets``: a list of
    ``{title, caption, src, exports}`` (paths relative to ``out``), empty without plates."""
    tables = plate_tables(results)
    if not tables:
        return []
    rates = trial_rates(results)
    assets = out / "assets"
    assets.mkdir(parents=True, exist_ok=True)
    items = []
    for pid, table in tables.items():
        for trial, rows in table.groupby("trial", sort=True):
            rate = rates.get((pid, trial))
            if rate is None:  # the QC table is the study's: a trial it lacks is not reported
                continue
            base = assets / f"forceplates_{pid}_{trial}"
            paths = save_figure(plate_figure(rows, rate, f"{pid} — {trial}"), base)
            exports = [(fmt.upper(), Path(p).relative_to(out).as_posix())
                       for fmt, p in ((k.rsplit("_", 1)[1], v) for k, v in paths.items())]
            n_plates = rows["plate"].nunique()
            loaded = rows.groupby("frame")["loaded"].any()
            items.append({
                "title": f"Force plates — {pid}, {trial}",
                "caption": (f"{n_plates} plate(s): vertical ground reaction force and centre of "
                            "pressure per plate over the trial (filtered, at the marker frames); "
                            f"at least one plate loaded in {int(loaded.sum())} of {len(loaded)} "
                            "frames; the CoP is undefined where a plate carries less than the "
                            "CoP threshold."),
                "src": exports[0][1], "exports": exports})
    return items


def force_plate_methods(fp: dict) -> str:
    """The methods paragraph on the force plates (``force_plates`` section)."""
    if not fp["enabled"]:
        return "Force plates were not read."
    moving = (f"Plates were taken to ride on the platform: the inertia of their top "
              f"({fp['top_mass_kg']:g} kg, centre of mass {fp['top_com_below_surface_m']:g} m below "
              "the surface) times the platform acceleration from its markers was subtracted from "
              "force and moment before the CoP (an approximation: rigid top, no platform rotation), "
              "and their surface centres moved with the platform."
              if fp["move_with_platform"] else "Plates were taken as fixed to the lab floor.")
    zero = ("Each plate channel's mean over the frames the file states the plates unloaded in "
            "(FORCE_PLATFORM:ZERO) was subtracted first, where the file gave such a range (the QC "
            "table says where it did)." if fp["remove_zero_offset"] else
            "No baseline (FORCE_PLATFORM:ZERO) was subtracted.")
    contact = (" Where a plate lay under one foot only (no BoS marker of the other foot over it), "
               "the plate decided that foot's contact instead of the markers: a foot wholly over "
               f"the plate was in contact while the plate carried at least {fp['cop_threshold_n']:g} "
               "N, a foot across its edge while it was loaded; with both feet over one plate, or "
               "none, the marker rule decided." if fp["contact_from_plates"] else
               " Foot contact was decided from the markers only.")
    return ("Force plates (where a file has them): forces and moments were computed from "
            "the analog channels with the file's FORCE_PLATFORM calibration (ezc3d's conventions). "
            f"{zero} They were converted to SI units "
            "and the lab frame, low-pass filtered with a "
            f"{fp['filter_order']}th-order zero-lag Butterworth filter at {fp['cutoff_hz']:g} Hz at "
            "the analog rate (below half the marker rate, so that the decimation does not alias) "
            "and sampled at the analog sample synchronous with each marker frame. " + moving +
            " The centre of pressure was (−M_y/F_z, M_x/F_z) from the surface centre, undefined "
            f"below {fp['cop_threshold_n']:g} N of vertical force." + contact)
