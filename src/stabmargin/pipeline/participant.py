"""Process every trial of one participant in one job, writing nothing until all succeeded."""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from stabmargin.kinematics.segments import SegmentModel
from stabmargin.io.tables import project_relative, write_all_or_nothing
from stabmargin.io.c3d import C3DReadError
from stabmargin.io.forceplates import ForcePlateReadError, read_trial
from stabmargin.io.labels import LabelRules
from stabmargin.markers import MarkerData
from stabmargin.kinematics.landmarks import MarkerSet, MarkerSetError, calibrate_clusters
from stabmargin.pipeline.forceplates import empty_table, plates_table
from stabmargin.pipeline.points import points_table
from stabmargin.pipeline.subject import subject_measurements
from stabmargin.pipeline.support import hull_summary, plates_decide_contact
from stabmargin.pipeline.trial import (TrialSettings, kinematics, model_series,
                                       perturbation_outcomes, timeseries_table,
                                       trochanteric_height)


class TrialInputError(ValueError):
    """Problems with one participant's input files; the message lists each file."""


@dataclass
class Setup:
    markerset: MarkerSet
    model: SegmentModel
    settings: TrialSettings
    axis_map: dict
    labels: LabelRules = LabelRules()

    @classmethod
    def from_config(cls, cfg: dict) -> "Setup":
        return cls(MarkerSet.from_yaml(cfg["markerset"]), SegmentModel.from_yaml(cfg["segment_model"]),
                   TrialSettings.from_config(cfg), cfg["axis_map"],
                   LabelRules.from_config(cfg["labels"]))


def read_all(trials: pd.DataFrame, axis_map: dict, markers: list[str] | None = None,
             labels: LabelRules | None = None, plates: dict | None = None
             ) -> tuple[dict[str, MarkerData], dict]:
    """Read every trial's C3D file once: its markers (only ``markers``, if given, by the label
    rules ``labels``) and, by the ``force_plates`` section ``plates``, its force plates (None
    for static trials, and for all when the section is off or not given); raise one error
    naming every unreadable file."""
    data, found, problems = {}, {}, []
    for row in trials.itertuples():
        wanted = bool(plates and plates["enabled"] and row.condition != "static")
        try:
            data[row.trial], found[row.trial] = read_trial(
                row.path, axis_map, markers, labels, wanted,
                bool(plates and plates["remove_zero_offset"]))
        except ForcePlateReadError as exc:
            problems.append(f"{exc} (set force_plates.enabled: false to skip the plates)")
        except C3DReadError as exc:
            problems.append(str(exc))
    if problems:
        raise TrialInputError("\n".join(problems))
    return data, found


def summary_rows(series: dict, rate_hz: float) -> dict[str, dict]:
    """Whole-trial MoS summaries per model (apply to every condition, gait included)."""
    out = {}
    for model, s in series.items():
        if not model.startswith("_"):
            out[model] = {f"mos_{ax}_{stat}_m": float(fn(s[f"mos_{ax}"])) if np.isfinite(s[f"mos_{ax}"]).any()
                          else np.nan for ax in ("ap", "ml") for stat, fn in
                          (("min", np.nanmin), ("mean", np.nanmean))}
            out[model].update(hull_summary(s["mos_hull"], rate_hz))
    return out


@dataclass
class Participant:
    """Everything the per-trial stages need for one participant, read and checked up front."""

    setup: Setup
    pid: str
    trials: pd.DataFrame
    kins: dict
    troch_m: float
    troch_source: str
    plates: dict = field(default_factory=dict)  # trial -> ForcePlateData or None
    subject_qc: dict = field(default_factory=dict)  # pipeline.subject: value and source each
    leg_length_m: float = np.nan  # Hof's pendulum length where the sheet gives it


def prepare_participant(cfg: dict, participant: pd.Series, trials: pd.DataFrame) -> Participant:
    """Read every included trial, calibrate clusters, preprocess, and find trochanteric height.

    Every input problem is raised here, before anything is written.
    """
    setup = Setup.from_config(cfg)
    pid = participant["participant"]
    trials = trials[trials["include"]]
    data, plates = read_all(trials, setup.axis_map, setup.markerset.referenced_markers(),
                            setup.labels, cfg["force_plates"])
    subject, subject_qc = subject_measurements(participant, trials, data)
    calibration = {}
    if setup.markerset.cluster_definitions():
        static = trials[trials["condition"] == "static"]
        if static.empty:
            raise TrialInputError(f"participant {pid}: marker set '{setup.markerset.name}' has "
                                  "cluster-defined landmarks but no static trial is listed")
        calibration = calibrate_clusters(setup.markerset, data[static.iloc[0]["trial"]])
    kins, static_floor = {}, None
    # the static trial first: without platform markers its feet give the floor of every trial
    for row in sorted(trials.itertuples(), key=lambda r: r.condition != "static"):
        try:
            kins[row.trial] = kin = kinematics(data[row.trial], setup.markerset, setup.settings,
                                               calibration, static_floor=static_floor,
                                               support_moves=row.condition == "perturbation",
                                               subject=subject)
        except (KeyError, MarkerSetError) as exc:
            raise TrialInputError(str(exc).strip("'\"")) from None
        if row.condition == "static" and static_floor is None and np.isfinite(kin.floor_z_m).any():
            static_floor = (float(np.nanmedian(kin.floor_z_m)), row.trial)
        _check_velocity_frame(setup, kin, row)
    troch = participant.get("trochanteric_height_m", np.nan)
    troch_source = "participant sheet"
    if not np.isfinite(troch):
        quiet = [t for t in trials.itertuples() if t.condition in ("quiet", "static")]
        source_trial = quiet[0].trial if quiet else trials.iloc[0]["trial"]
        troch = trochanteric_height(kins[source_trial], setup.markerset)
        troch_source = f"measured in trial '{source_trial}'"
    return Participant(setup, pid, trials, kins, float(troch), troch_source, plates, subject_qc,
                       float(participant.get("leg_length_m", np.nan)))


def _check_velocity_frame(setup: Setup, kin, row) -> None:
    """The CoM velocity relative to a platform whose motion is unknown would silently be the lab
    velocity: with no platform marker in the trial, ``stability.velocity_frame`` must say lab."""
    if setup.settings.velocity_frame == "platform" and not kin.platform_qc["platform_markers_used"]:
        listed = ", ".join(setup.markerset.platform) or "none: platform: []"
        raise TrialInputError(
            f"{kin.data.source}: stability.velocity_frame is 'platform' but the trial has no "
            f"platform marker of marker set '{setup.markerset.name}' ({listed}), so the "
            "platform's velocity is unknown; set stability.velocity_frame: lab (CoM velocity in "
            "the lab frame: a fixed floor, or a platform whose motion is not tracked)")


def process_participant(cfg: dict, participant: pd.Series, trials: pd.DataFrame) -> dict[str, pd.DataFrame]:
    """Run the trial chain on every included trial of one participant.

    Returns tidy tables: ``timeseries``, ``outcomes``, ``qc``, ``gaps``, ``quiet`` and
    ``points`` (the filtered markers and landmarks, ``pipeline.points``) and ``forceplates``
    (``pipeline.forceplates``; no rows for trials without plates).
    """
    part = prepare_participant(cfg, participant, trials)
    setup, pid, trials, kins, troch, troch_source = (part.setup, part.pid, part.trials, part.kins,
                                                     part.troch_m, part.troch_source)
    tables = {k: [] for k in ("timeseries", "outcomes", "qc", "gaps", "quiet", "points",
                              "forceplates")}
    for row in trials.itertuples():
        if row.condition == "static":
            continue
        kin = kins[row.trial]  # force plates: their rows, the contact they decide, QC columns
        plates, plate_qc = plates_table(row.trial, part.plates.get(row.trial), kin.data.first_frame,
                                        kin.data.n_frames, cfg["force_plates"], kin.platform_m)
        kin.contact, contact_counts = plates_decide_contact(
            kin.feet_m, kin.contact, part.plates.get(row.trial), plates, cfg["force_plates"],
            kin.platform_m)
        _one_trial(setup, kin, row, troch, tables, part.leg_length_m)
        tables["points"].append(points_table(row.trial, kin, setup.markerset))
        tables["forceplates"].append(plates)
        tables["qc"][-1] = tables["qc"][-1].assign(
            **plate_qc, **contact_counts, **{f"subject_{k}": v for k, v in part.subject_qc.items()},
            omega0_length=("leg_length_m (participant sheet)" if np.isfinite(part.leg_length_m)
                           else "leg_factor x trochanteric height"))
    meta = {"participant": pid, "trochanteric_height_m": troch,
            "trochanteric_height_source": troch_source, **setup.settings.columns(),
            "cfg_markerset": setup.markerset.name, "cfg_segment_model": setup.model.name}
    out = {}
    for key, parts in tables.items():
        df = pd.concat(parts, ignore_index=True) if parts else pd.DataFrame()
        if key == "forceplates":  # large: the participant only
            out[key] = (df if parts else empty_table()).assign(participant=pid)
            continue
        if key == "points":  # large: the participant only; categories keep the file small
            out[key] = df.assign(participant=pid).astype(
                {"trial": "category", "role": "category", "point": "category"})
            continue
        for col, value in meta.items():
            if col not in df.columns:
                df[col] = value
        out[key] = df
    return out


def _one_trial(setup: Setup, kin, row, troch_m: float, tables: dict,
               leg_length_m: float = np.nan) -> None:
    ids = {"trial": row.trial, "condition": row.condition, "direction": row.direction,
           "magnitude": row.magnitude}
    series = model_series(kin, setup.model, setup.settings, troch_m, leg_length_m)
    ts = timeseries_table(kin, series)
    tables["timeseries"].append(ts.assign(**ids))
    summary = summary_rows(series, kin.data.rate_hz)
    events = {}
    if row.condition == "perturbation":
        rows, events = perturbation_outcomes(kin, series, setup.settings, row.direction,
                                             setup.model.reference,
                                             getattr(row, "onset_frame", None),
                                             getattr(row, "end_frame", None))
        outcome = pd.DataFrame([{**ids, **r, **summary[r["model"]]} for r in rows])
    else:
        outcome = pd.DataFrame([{**ids, "model": m, **s} for m, s in summary.items()])
    for key in ("onset_frame", "stepped", "max_foot_displacement_m"):
        outcome[key] = events.get(key)
    tables["outcomes"].append(outcome)
    gaps = kin.gaps.assign(**ids)
    tables["gaps"].append(gaps)
    tables["qc"].append(pd.DataFrame([{
        **ids, "file": project_relative(kin.data.source), "rate_hz": kin.data.rate_hz, "n_frames": kin.data.n_frames,
        "units_in_file": kin.data.meta.get("units_in_file"),
        "n_gaps": len(gaps), "n_gaps_filled": int(gaps["filled"].sum()) if len(gaps) else 0,
        "n_gaps_left": int((~gaps["filled"]).sum()) if len(gaps) else 0,
        "n_samples_filled": kin.n_filled, "n_samples_dropped_by_filter": kin.n_dropped_by_filter,
        "never_seen_markers": ",".join(m for m, j in zip(kin.data.labels, range(len(kin.data.labels)))
                                       if np.isnan(kin.data.points_m[:, j]).all()),
        **kin.platform_qc, "floor_source": kin.floor_source,
        "contact_rule": kin.contact_rule,
        "velocity_frame": setup.settings.velocity_frame,
        **contact_qc(kin.contact),
        "omega0_ap_rad_s": series["_omega"]["ap"], "omega0_ml_rad_s": series["_omega"]["ml"],
        **{k: v for k, v in events.items() if k not in ("stepped",)},
        "stepped": events.get("stepped")}]))
    if row.condition == "quiet" and setup.markerset.xiphoid:
        xiph = kin.resolver(setup.markerset.xiphoid)
        tables["quiet"].append(pd.DataFrame([{
            **ids, "model": m, **{f"com_{a}_rel_xiphoid_m": float(np.nanmean(s["com"][:, i] - xiph[:, i]))
                                  for i, a in enumerate("xyz")},
            "com_ml_mean_m": float(np.nanmean(s["com"][:, 1])),
            "com_vml_mean_m_s": float(np.nanmean(s["vel"][:, 1]))}
            for m, s in series.items() if not m.startswith("_")]))


def contact_qc(contact: dict[str, np.ndarray]) -> dict[str, int]:
    """Frames per contact state of a trial: ``frames_without_contact`` (no foot in contact: the
    BoS is empty, MoS NaN) and ``frames_on_one_foot`` (a step or a lifted foot)."""
    if not contact:
        return {"frames_without_contact": 0, "frames_on_one_foot": 0}
    n_down = np.sum([np.asarray(c, bool) for c in contact.values()], axis=0)
    return {"frames_without_contact": int((n_down == 0).sum()),
            "frames_on_one_foot": int((n_down == 1).sum())}


def write_tables(tables: dict[str, pd.DataFrame], paths: dict[str, str | Path]) -> None:
    """Write each table to its Parquet path, all-or-nothing."""
    write_all_or_nothing({Path(path): (lambda tmp, df=tables[key]: df.to_parquet(tmp, index=False))
                          for key, path in paths.items()})
