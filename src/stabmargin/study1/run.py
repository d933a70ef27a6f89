"""`statistics` subcommand: Study 1's ANOVAs, tables and figures in one job."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from stabmargin.kinematics.segments import SegmentModel


def segment_fractions(model: SegmentModel) -> pd.DataFrame:
    """Renormalised mass fraction of every segment of every variant (Table 4.2's left part)."""
    return pd.DataFrame([{"model": v, "segment": seg, "mass_fraction": rho}
                         for v in model.variants for seg, rho in model.mass_fractions(v).items()])


def statistics_options(cfg: dict, model: SegmentModel) -> dict:
    """Options of :func:`stabmargin.study1.run_study1_statistics` from the workflow config."""
    st = cfg["statistics"]
    return {"reference_model": model.reference, "gg_correction": st["sphericity_correction"],
            "alpha": st["alpha"], "sphericity_alpha": st["sphericity_alpha"],
            "r_average": st["r_average"],
            "manual_exclusions": list(st["exclusions"])}


def example_trace(results: Path, outcomes: pd.DataFrame, definition: str) -> dict | None:
    """Figure 4.1's data: the first small forward (else any) perturbation trial of the cohort."""
    pert = outcomes[(outcomes["condition"] == "perturbation") & (outcomes["magnitude"] == "small")
                    & (outcomes["mos_peak_definition"] == definition)]
    if pert.empty:
        return None
    forward = pert[pert["direction"] == "forward"]
    pick = (forward if len(forward) else pert).sort_values(["participant", "trial"]).iloc[0]
    ts = pd.read_parquet(results / "participants" / pick["participant"] / "timeseries.parquet",
                         filters=[("trial", "==", pick["trial"])])
    axis = "ap" if pick["direction"] in ("forward", "backward") else "ml"
    rate = 1.0 / np.median(np.diff(ts["time_s"].unique()))
    first = ts["frame"].min()
    rows = pert[(pert["participant"] == pick["participant"]) & (pert["trial"] == pick["trial"])]
    onset = (rows["onset_frame"].iloc[0] - first) / rate
    window_s = float(rows["cfg_window_s"].iloc[0])
    return {"series": ts.rename(columns={f"mos_{axis}_m": "mos_m"})[["frame", "time_s", "model", "mos_m"]],
            "window_s": (onset, onset + window_s),
            # a model without MoS_peak (a gap in its window) has no instant to mark
            "peak_time_s": {r.model: (r.mos_peak_frame - first) / rate for r in rows.itertuples()
                            if pd.notna(r.mos_peak_frame)}}


def cmd_statistics(args) -> None:
    """Study 1 statistics: exclusions, cell means, RM ANOVAs with sphericity handling, post hoc
    tests, Tables 4.2/4.3 (CSV, LaTeX) and Figures 4.1/4.2 (SVG, PDF)."""
    from stabmargin.config import load_config
    from stabmargin.study1.analysis import run_study1_statistics

    cfg = load_config(args.config)
    results = Path(cfg["results_dir"]) / "study1"
    model = SegmentModel.from_yaml(cfg["segment_model"])
    definition = cfg["statistics"]["mos_peak_definition"]
    outcomes = pd.read_parquet(results / "trial_outcomes.parquet")
    quiet = pd.read_parquet(results / "quiet_com.parquet").rename(columns={
        f"com_{a}_rel_xiphoid_m": f"com_{a}_m" for a in "xyz"})
    selected = outcomes[outcomes["mos_peak_definition"] == definition]
    written = run_study1_statistics(selected, quiet, segment_fractions(model),
                                    statistics_options(cfg, model), results,
                                    example_trace=example_trace(results, outcomes, definition))
    print(f"statistics: {len(written)} files -> {results}")


def add_parser(sub) -> None:
    p = sub.add_parser("statistics", help="Study 1 ANOVAs, tables and figures (one job)",
                       description=cmd_statistics.__doc__)
    p.add_argument("--config", default="config/config.yaml", help="workflow configuration (YAML)")
    p.set_defaults(func=cmd_statistics)
