"""Command-line interface: every workflow stage runs without Snakemake.

    python -m stabmargin --help
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

DESCRIPTION = """\
Dynamic stability margins from motion capture (after Inkol 2018).

Every stage of the Snakemake workflow is a subcommand; each reads the same YAML
configuration (validated against stabmargin/schemas/config.schema.yaml, defaults filled).
Typical order: validate -> process (per participant) -> aggregate -> statistics / fsr -> report.
"""


def _config(args):
    from .config import load_config

    return load_config(args.config)


def cmd_validate(args) -> None:
    """Validate the configuration and both sheets, then open every included trial (header and
    parameters only) and check its labels against the marker set; print a summary. Every
    missing landmark of every trial is reported in one message, before any job runs."""
    from stabmargin.io.labels import LabelRules
    from stabmargin.io.sheets import load_sheets
    from stabmargin.kinematics.landmarks import MarkerSet
    from stabmargin.pipeline.labels_check import check_trials

    cfg = _config(args)
    people, trials = load_sheets(cfg["dataset"]["participants"], cfg["dataset"]["trials"],
                                 cfg["dataset"]["root"])
    markerset = MarkerSet.from_yaml(cfg["markerset"])
    report = check_trials(trials[trials["include"]], markerset,
                          LabelRules.from_config(cfg["labels"]), cfg["stability"],
                          lateral=cfg["fsr"]["enabled"])
    onsets = ", ".join(f"{n} {where}" for where, n in sorted(report["onsets"].items()))
    print(f"ok: {len(people)} participants, {len(trials)} trials "
          f"({int(trials['include'].sum())} included); {report['checked']} trial files hold every "
          f"landmark of marker set '{markerset.name}'"
          + (f"; perturbation onsets from: {onsets}" if onsets else ""))


def cmd_inspect(args) -> None:
    """Describe C3D files from their header and parameters: labels (with the prefixes read
    away), frames, rate, units, subjects, events, force plates, analog channels; with a marker
    set, which landmarks resolve and, for those that do not, the closest labels of the file.
    The label rules are those of the configuration's ``labels`` section."""
    from stabmargin.io.c3d_header import read_c3d_summary
    from stabmargin.io.labels import LabelRules
    from stabmargin.kinematics.landmarks import MarkerSet
    from stabmargin.pipeline.labels_check import describe

    rules = LabelRules.from_config(_config(args)["labels"]) if args.config else LabelRules()
    markerset = MarkerSet.from_yaml(args.markerset) if args.markerset else None
    wanted = markerset.referenced_markers() if markerset else None
    for path in args.files:
        print("\n".join(describe(read_c3d_summary(path, rules, wanted), markerset)))


def _participant(args):
    """Validated config, the participant's sheet row and its trials (every sheet row checked)."""
    from stabmargin.io.sheets import participant_sheets

    cfg = _config(args)
    return (cfg, *participant_sheets(cfg["dataset"], args.participant))


def cmd_process(args) -> None:
    """Run the per-trial chain on every included trial of one participant."""
    from stabmargin.pipeline.participant import process_participant, write_tables

    tables = process_participant(*_participant(args))
    out = Path(args.out_dir)
    write_tables(tables, {k: out / f"{k}.parquet" for k in tables})
    print(f"{args.participant}: {tables['qc'].shape[0]} trials processed -> {out}")


def cmd_record(args) -> None:
    """Write one rerun recording (.rrd) per trial of one participant, drawn from the tables
    that `process` wrote for that participant (nothing is recomputed)."""
    from stabmargin.viz.participant import record_participant

    cfg, person, trials = _participant(args)
    processed = args.processed_dir or _processed_dir(cfg, args.participant)
    written = record_participant(cfg, person, trials, processed, args.out_dir)
    print(f"{args.participant}: {len(written)} recordings -> {args.out_dir}")


def cmd_record_xi(args) -> None:
    """Write one rerun recording of ξ(t) per large leftward trial: its state moving against the
    time-resolved FSR boundary at the trial's platform time (from the lateral stage's
    xi_series.csv and the FSR stage's fsr_surface.csv)."""
    import pandas as pd

    from stabmargin.fsr.continuous import BoundarySurface
    from stabmargin.io.tables import write_json_atomic
    from stabmargin.viz.xi import record_xi

    series = pd.read_csv(args.series)
    rules = list(dict.fromkeys(series["start_state"]))
    points = pd.read_csv(args.surface)
    points = points[points["start_state"] == rules[0]]
    surface = BoundarySurface(points, args.cbar_step)
    out = Path(args.out_dir)
    index = record_xi(series[series["start_state"] == rules[0]], surface,
                      float(points["l_B_m"].dropna().iloc[0]), out)
    write_json_atomic({"recordings": index}, out / "index.json")
    print(f"record-xi: {len(index)} recordings -> {out}")


def _processed_dir(cfg: dict, participant: str) -> Path:
    """Where the workflow's `process` rule writes a participant's tables."""
    return Path(cfg["results_dir"]) / "study1" / "participants" / participant


def cmd_aggregate(args) -> None:
    """Concatenate per-participant tables into the study-level tables."""
    from stabmargin.pipeline.aggregate import aggregate

    aggregate(args.inputs, Path(args.out_dir))


def cmd_report(args) -> None:
    """Build the HTML report of a run (methods, tables, figures, recordings, provenance)."""
    from stabmargin.report.build import build_report
    from stabmargin.io.sheets import load_sheets

    cfg = _config(args)
    _, trials = load_sheets(cfg["dataset"]["participants"], cfg["dataset"]["trials"], cfg["dataset"]["root"])
    inputs = [Path(p) for p in trials["path"]]
    index = build_report(cfg, cfg["results_dir"], cfg["reports_dir"], inputs)
    print(f"report: {index}")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="python -m stabmargin", description=DESCRIPTION,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    def add(name, func, help_text):
        p = sub.add_parser(name, help=help_text, description=func.__doc__)
        p.set_defaults(func=func)
        return p

    p = add("validate", cmd_validate, "check the configuration and the participant and trial sheets")
    p.add_argument("--config", default="config/config.yaml", help="workflow configuration (YAML)")
    p = add("inspect", cmd_inspect, "describe C3D files: labels, frames, rate, units, subjects, "
                                    "events, force plates, analogs; landmarks of a marker set")
    p.add_argument("files", nargs="+", help="C3D files")
    p.add_argument("--markerset", default=None, help="marker set YAML: which landmarks resolve")
    p.add_argument("--config", default=None,
                   help="workflow configuration whose labels section (prefix, rename, subject) "
                        "applies; default: strip the files' subject prefixes only")
    p = add("process", cmd_process, "per-trial chain for one participant (fill, filter, CoM, xCoM, MoS)")
    p.add_argument("--config", default="config/config.yaml", help="workflow configuration (YAML)")
    p.add_argument("--participant", required=True, help="participant id of the sheet")
    p.add_argument("--out-dir", required=True,
                   help="folder for timeseries/outcomes/qc/gaps/quiet/points/forceplates.parquet")
    p = add("record", cmd_record, "rerun recordings (.rrd) of every trial of one participant")
    p.add_argument("--config", default="config/config.yaml", help="workflow configuration (YAML)")
    p.add_argument("--participant", required=True, help="participant id of the sheet")
    p.add_argument("--processed-dir", default=None,
                   help="the participant's folder written by `process` (default "
                        "<results_dir>/study1/participants/<participant>)")
    p.add_argument("--out-dir", required=True, help="folder for <trial>.rrd")
    p = add("record-xi", cmd_record_xi, "rerun recordings of ξ(t) along every large leftward "
                                        "trial against the time-resolved FSR")
    p.add_argument("--series", required=True, help="xi_series.csv of the lateral stage")
    p.add_argument("--surface", required=True, help="fsr_surface.csv of the FSR stage")
    p.add_argument("--cbar-step", type=float, default=0.01,
                   help="c̄ grid step of the boundary (the continuous FSR's, default 0.01)")
    p.add_argument("--out-dir", required=True, help="folder for <participant>_<trial>.rrd")
    p = add("aggregate", cmd_aggregate, "concatenate per-participant tables into study tables")
    p.add_argument("--out-dir", required=True, help="study folder, e.g. results/study1")
    p.add_argument("inputs", nargs="+", help="per-participant folders written by `process`")
    p = add("report", cmd_report, "HTML report of a run into reports_dir/index.html")
    p.add_argument("--config", default="config/config.yaml", help="workflow configuration (YAML)")
    for register in _plugins():
        register(sub)
    return parser


def _plugins():
    """Subcommands registered by the stage modules (each imports its heavy dependencies lazily)."""
    from stabmargin.cohort.cli import add_parser as cohort
    from stabmargin.study2.run import add_parser as lateral
    from stabmargin.study1.run import add_parser as statistics
    from stabmargin.study2.fsr_run import add_parser as fsr_parser

    def record_fsr(args):  # recordings are a layer above the FSR stage; imported when used
        from stabmargin.viz.fsr_solutions import record_command
        return record_command(args)

    def fsr(sub):
        return fsr_parser(sub, record=record_fsr)

    return [cohort, statistics, fsr, lateral]


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        code = args.func(args)
    except (ValueError, KeyError, OSError) as exc:
        # str(KeyError) adds quotes around the message; other messages keep theirs
        message = exc.args[0] if isinstance(exc, KeyError) and exc.args else str(exc)
        print(f"error: {message}", file=sys.stderr)
        return 1
    return int(code or 0)  # a stage's own status, e.g. 3 = `fsr solve` with failed points
