"""ξ at P1/P2 with each participant's own FSR beside the generic one (beyond the thesis): how
much the adjusted lateral MoS changes, and whether the strategy effect survives."""
from __future__ import annotations

import numpy as np
import pandas as pd

KEYS = ["participant", "trial", "event", "fsr_model"]


def read_subject_fsrs(path, rule: str) -> dict[str, pd.DataFrame]:
    """Participant -> long continuous FSR (condition, c_bar, boundary_m, l_b_m) of start-state
    rule ``rule`` from the subject-specific ``fsr_continuous.csv``."""
    wide = pd.read_csv(path)
    wide = wide[wide["start_state"] == rule]
    if wide.empty:
        raise ValueError(f"{path}: no subject-specific FSR for start-state rule {rule!r}")
    out = {}
    for pid, part in wide.groupby("participant"):
        long = part.drop(columns=["participant", "start_state"]).melt(
            id_vars=["cbar", "l_B_m"], var_name="condition", value_name="boundary_m")
        long = long.rename(columns={"cbar": "c_bar", "l_B_m": "l_b_m"}).dropna(subset=["boundary_m"])
        out[pid] = long[long["condition"] != "Hof"].reset_index(drop=True)
    return out


def change_table(generic: pd.DataFrame, own: pd.DataFrame) -> pd.DataFrame:
    """Per trial, event and FSR model (S, Pmid, Ppeak): ξ (cm) with the generic and with the
    participant's own FSR, and the change (own − generic)."""
    g = generic[~generic["fsr_model"].eq("Hof") & generic["event"].isin(["P1", "P2"])]
    o = own[~own["fsr_model"].eq("Hof")]
    both = g[KEYS + ["strategy", "c_bar", "mos_cm"]].merge(
        o[KEYS + ["mos_cm", "boundary_m"]], on=KEYS, suffixes=("_generic", "_own"))
    both["change_cm"] = both["mos_cm_own"] - both["mos_cm_generic"]
    return both


def change_summary(changes: pd.DataFrame) -> pd.DataFrame:
    """Mean ± SD over trials per event, strategy and FSR model of ξ generic, ξ own and the change
    (cm), with the largest |change| and n (trials with both defined)."""
    ok = changes.dropna(subset=["mos_cm_generic", "mos_cm_own"])
    g = ok.groupby(["event", "strategy", "fsr_model"])
    out = g[["mos_cm_generic", "mos_cm_own", "change_cm"]].agg(["mean", "std"])
    out.columns = [f"{c}_{s}" for c, s in out.columns]
    out["max_abs_change_cm"] = g["change_cm"].apply(lambda x: float(np.abs(x).max()))
    return out.join(g.size().rename("n")).reset_index()


def strategy_effects(anova_generic: pd.DataFrame, anova_own: pd.DataFrame) -> pd.DataFrame:
    """The mixed ANOVA's strategy effect and interaction per event with the generic FSR and
    with each participant's own: F, p (sphericity-corrected where applied), significant — does
    the strategy effect survive?"""
    rows = []
    for fsr, table in (("generic", anova_generic), ("own", anova_own)):
        for r in table.to_dict("records"):
            source = r.get("source") if isinstance(r.get("source"), str) else r.get("effect")
            if source in ("strategy", "interaction", "not computed"):
                rows.append({"fsr": fsr, "event": r.get("event"), "source": source,
                             "F": r.get("F"), "p": r.get("p_report"),
                             "significant": r.get("significant"), "F_report": r.get("F_report"),
                             "note": r.get("note")})
    return pd.DataFrame(rows)
