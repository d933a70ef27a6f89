"""HTML report of a run: methods from the configuration used, tables, figures, recordings, provenance.

The report is a self-contained folder: ``index.html`` plus ``assets/`` (copies of every table and
figure it shows, with their CSV/LaTeX/PDF exports) and links to the recordings beside it.
"""
from __future__ import annotations

import hashlib
import json
import platform
import shutil
from dataclasses import dataclass, field
from datetime import datetime, timezone
from importlib import metadata
from pathlib import Path

import jinja2
import pandas as pd
import yaml

from stabmargin.kinematics.segments import SegmentModel
from stabmargin.io.tables import write_text_atomic
from stabmargin.config import config_hash
from stabmargin.fsr.rules import omega0_per_s
from stabmargin.report.plates import force_plate_methods, plate_panels

TEMPLATES = Path(__file__).resolve().parent / "templates"
PINNED = ["numpy", "scipy", "pandas", "pyarrow", "ezc3d", "casadi", "pingouin", "rerun-sdk",
          "matplotlib", "Jinja2", "PyYAML", "jsonschema", "snakemake"]

#: Artefacts the report shows when a run produced them: path below results -> (section, title, caption).
ARTEFACTS = {
    "study1/table_4_2.csv": ("study1", "Table 4.2 — segment proportions and quiet-stance CoM",
                             "Mass fractions per model and quiet-stance CoM relative to the xiphoid, mean (± SEM)."),
    "study1/table_4_3.csv": ("study1", "Table 4.3 — agreement of the simplified models with WFM",
                             "Mean (± SE) of r, RMS and ME per simplified model and direction; F, p of the "
                             "repeated-measures ANOVA; letters mark significantly different pairs."),
    "study1/anova.csv": ("study1", "Repeated-measures ANOVAs", "One-way RM ANOVA per direction and outcome "
                         "(factor: model), Mauchly's test and Greenhouse–Geisser correction."),
    "study1/posthoc.csv": ("study1", "Post hoc comparisons", "Bonferroni-adjusted paired t-tests."),
    "study1/figure_4_1.svg": ("study1", "Figure 4.1 — single-trial MoS and error",
                              "MoS per model and the error against WFM; shaded: analysis window; markers: peak instants."),
    "study1/figure_4_2.svg": ("study1", "Figure 4.2 — MoS_peak per model and direction",
                              "Mean ± SE across participants; brackets: Bonferroni-significant pairs."),
    "study1/mos_peak_summary.csv": ("study1", "MoS_peak per model and direction",
                                    "Mean (SD) over trials of MoS_peak (m), each definition named, "
                                    "and of MoS_hull (m) at the same instant: the signed distance "
                                    "of the xCoM to the convex hull of the feet in contact."),
    "study1/mos_summary.csv": ("study1", "Whole-trial minima of the margins",
                               "Mean over trials of each trial's minimum MoS along AP, along ML, "
                               "and of MoS_hull (m; negative: the xCoM outside the BoS), per "
                               "condition, direction, magnitude and model."),
    "fsr/fsr_points.csv": ("study2", "Feasible stability regions beside Hof's",
                           "Every FSR point: boundary ċ/ω0 (m, negative = rightward) and Hof's, solver status, "
                           "iterations, objective, constraint violation, wall time, starts; failed points are "
                           "marked failed and left out of the continuous FSR."),
    "fsr/fsr_start_states.csv": ("study2", "FSR boundaries under each start-state rule",
                                 "Boundary ċ/ω0 (cm) of every point under the free, lift_only and "
                                 "foot_at_rest rules beside Hof's, with each solve's status; S′ and "
                                 "S″ start in single support, where no rule applies."),
    "lateral/figure_fsr_start_states.svg": ("study2", "FSR under each start-state rule",
                                            "Upper boundaries of S, Pmid and Ppeak under the free, "
                                            "lift_only and foot_at_rest rules beside Hof's; × marks a "
                                            "point that failed under that rule."),
    "lateral/table_6_3_start_states.csv": ("study2", "Table 6.3 under each start-state rule",
                                           "Mean ± SD of ξ (cm) per event, strategy and FSR model, one "
                                           "column per start-state rule."),
    "lateral/figure_fsr.svg": ("study2", "FSR boundaries", "Boundary ċ/ω0 (cm) against c̄ for every condition, "
                               "beside Hof's; × marks a point that failed."),
    "lateral/strategy_qc.csv": ("qc", "Strategy per large leftward trial", "fBoS (counterbalance) or ΔBoS (step) "
                                "from the right BoS boundary's displacement, with the evidence and P1/P2 frames."),
    "lateral/table_6_3.csv": ("study2", "Table 6.3 — adjusted lateral MoS", "Mean ± SD per condition, strategy and FSR model."),
    "lateral/anova.csv": ("study2", "Mixed ANOVAs", "Within: FSR model; between: strategy; a participant "
                          "who used both strategies counts as one case per strategy."),
    "lateral/posthoc.csv": ("study2", "Mixed ANOVA post hoc comparisons",
                            "Bonferroni-adjusted t-tests after a significant effect: p_unc raw, p_bonf "
                            "corrected over the family named in each row (family_size comparisons)."),
    "lateral/lmm_tests.csv": ("study2", "Linear mixed model — test of each term",
                              "The mixed ANOVA treats a participant's two strategies as independent "
                              "cases; the linear mixed model fits the same cell means with a random "
                              "intercept per participant, so the repeated participant is modelled as "
                              "one person. Wald χ² per term (type III, sum-to-zero contrasts); status "
                              "says whether the model was fitted, and why not."),
    "lateral/lmm.csv": ("study2", "Linear mixed model — fixed effects and variances",
                        "Coefficients (cm) with Wald z, p and 95 % interval; each level's deviation from "
                        "the mean of the cell means (the last level of each factor is minus the sum of "
                        "the others); the variances (cm²) of the random intercepts and the residual."),
    "lateral/figure_6_4.svg": ("study2", "Figure 6.4 — states at P1", "FSR boundaries with every trial's state at P1."),
    "lateral/figure_6_6.svg": ("study2", "Figure 6.6 — states at P2", "FSR boundaries with every trial's state at P2."),
    "lateral/figure_fsr_surface.svg": ("study2", "Time-resolved FSR (beyond the thesis)",
                                       "Upper boundary ċ/ω0 (cm) of the perturbation FSR over c̄ and "
                                       "the platform time from the onset to the end of the "
                                       "deceleration; dots: solved points, ×: failed points (the "
                                       "surface is blank around them); dashed: P1 and P2, the "
                                       "thesis' Pmid and Ppeak."),
    "lateral/figure_xi_series.svg": ("study2", "ξ(t) along the large leftward trials",
                                     "Adjusted lateral MoS at every frame from the onset against the "
                                     "time-resolved FSR at the trial's platform time, per strategy "
                                     "(mean ± SD; thin: trials); markers: ξ at P1 (○) and P2 (□)."),
    "lateral/table_xi.csv": ("study2", "Minimum of ξ(t) per strategy",
                             "Mean and SD over trials of the minimum of ξ(t) (cm), its time after "
                             "the onset (s), and ξ at P1 and P2 (cm); n trials."),
    "fsr/fsr_surface.csv": ("study2", "Time-resolved FSR points",
                            "Every point of the surface: platform time, c̄, boundary ċ/ω0 (m), "
                            "solver status, iterations, starts; P1/P2 rows are the Pmid/Ppeak NLPs."),
    "lateral/table_subject_specific.csv": ("study2", "Subject-specific FSR: change of ξ",
                                           "ξ (cm) at P1/P2 with the generic FSR and with each "
                                           "participant's own (mean and SD over trials), the "
                                           "change own − generic and its largest magnitude."),
    "lateral/strategy_effect_subject.csv": ("study2", "Subject-specific FSR: does the strategy effect survive?",
                                            "The mixed ANOVA's strategy effect and interaction per "
                                            "event with the generic FSR and with each participant's own."),
    "fsr/subjects/bodies.csv": ("study2", "Subject-specific FSR: the scaled bodies",
                                "Per participant the height, mass, trochanteric height, stance BoS "
                                "width and ω0 that scale the six-body model."),
    "study1/qc_summary.csv": ("qc", "Trial quality control", "Gaps filled and left, onset and window end (and where each came from), velocity frame, floor of foot contact, stepping per trial."),
    "study1/exclusions.csv": ("qc", "Exclusions", "Trials excluded from the statistics, each with its reason."),
}
EXPORT_SUFFIXES = (".csv", ".tex", ".pdf", ".svg")


@dataclass
class Item:
    title: str
    caption: str
    kind: str                      # "table" | "figure"
    src: str                       # path relative to the report folder
    html: str = ""
    exports: list[tuple[str, str]] = field(default_factory=list)


def _plugin_gait_methods(model: SegmentModel) -> str | None:
    """The Plug-in Gait paragraph, where the segment model has Plug-in Gait segments."""
    if not any(s.proximal.startswith("pig_") for s in model.segments.values()):
        return None
    return (
        "Plug-in Gait (variants with pig_ segments): Vicon's joint centres from the markers and the "
        "subject's measurements — hip centres by Davis et al. (1991) from leg length, inter-ASIS "
        "and ASIS–trochanter distances; knee, ankle, elbow, wrist and hand centres by Plug-in "
        "Gait's chord function at half the knee, ankle, elbow, wrist width or hand thickness plus "
        "the marker radius from the lateral marker — and Dempster's segment masses and CoM "
        "locations as Plug-in Gait applies them (pelvis at 0.895 of the hip centres' midpoint → "
        "L5, thorax at 0.63 of C7 → L5 fixed in the thorax frame, femur and tibia at 0.433, foot "
        "at 0.5 of ankle centre → toe, humerus 0.436, radius 0.430, hand 0.3795, head at the head "
        "markers' centre). The subject's measurements came from the participant sheet, an empty "
        "cell filled from the C3D PROCESSING group of the participant's trials (the QC table "
        "names the source of each value)." + (
            " PiG_origins places the same masses at the segment origins, as Vicon Nexus 1.4 "
            "computed its CentreOfMass output; it is no physical CoM."
            if "PiG_origins" in model.variants else ""))


def _event_methods(events: dict) -> str:
    """How the onset and the window's end were chosen (issue 18): sheet, C3D events, detection."""
    named = [f"the onset at the event '{events['onset']}'" if events.get("onset") else "",
             f"the window's end at the first event '{events['end']}' after the onset"
             if events.get("end") else ""]
    named = " and ".join(n for n in named if n)
    context = f" (context '{events['context']}')" if events.get("context") and named else ""
    return ("A trial sheet's onset_frame and end_frame (C3D frame numbers) took precedence over "
            + (f"the C3D files' EVENT group, which set {named}{context} (time 0 = frame 1; a "
               "trial lacking the event was an error), and over " if named else "")
            + "the detection (QC onset_source, window_end_source).")


def methods_text(cfg: dict, model: SegmentModel, ocp: dict | None = None) -> list[str]:
    """Methods paragraphs generated from the configuration actually used."""
    pre, sta = cfg["preprocessing"], cfg["stability"]
    correction = ("with Winter's correction of the cut-off for the double pass"
                  if pre["correct_double_pass"] else
                  "without correction of the cut-off for the double pass (as in Visual3D and the thesis)")
    variants = "; ".join(f"{name} ({len(segs)} segments)" for name, segs in model.variants.items())
    paras = [
        f"Marker gaps of up to {pre['max_gap_s']:g} s were filled by cubic spline interpolation; longer "
        "gaps were left missing and reported; a model whose MoS is missing anywhere in a trial's "
        "analysis window has no MoS_peak and no error metrics for that trial (never a peak taken "
        "from the frames around the gap). Trajectories were low-pass filtered with a "
        f"{pre['filter_order']}th-order zero-lag Butterworth filter at {pre['cutoff_hz']:g} Hz "
        f"(a Butterworth design of order {pre['filter_order'] // 2} run forward and backward), "
        f"{correction}; series with "
        "remaining gaps were filtered per contiguous segment.",
        f"The whole-body centre of mass was computed under {len(model.variants)} segment models "
        f"({variants}) of the {model.name} model, mass fractions renormalised to sum to one. "
        "CoM velocity was taken by three-point central difference "
        + ("relative to the platform velocity."
           if sta.get("velocity_frame", "platform") == "platform" else
           "in the lab frame (stability.velocity_frame: lab; the platform's motion was not "
           "tracked, or the support was the fixed floor)."),
        *filter(None, [_plugin_gait_methods(model)]),
        f"The extrapolated CoM used ω0 = √(g/ℓ), g = {sta['gravity_m_s2']:g} m/s², with "
        f"ℓ = {sta['leg_factor_ap']:g} × trochanteric height (anteroposterior) and "
        f"{sta['leg_factor_ml']:g} × trochanteric height (mediolateral), or ℓ = the participant "
        "sheet's leg length (leg_length_m) on both axes where the sheet gives one (QC column "
        "omega0_length). "
        f"Foot contact: a foot was in contact in a frame when its lowest base-of-support marker "
        f"was less than {sta['contact_height_m']:g} m above the floor and moved slower than "
        f"{sta['contact_speed_m_s']:g} m/s relative to the platform; the floor was the platform "
        "markers' height (their mean, per frame) where the trial had platform markers, else "
        "the median over the quiet frames (every foot marker below the speed threshold) of the "
        "lowest foot-marker height in the participant's static trial, or in the trial itself "
        "without a static trial (never an assumed z = 0; the QC table's floor_source says "
        "which), and in a perturbation trial without platform markers contact was judged by "
        "the height alone (the feet's speed relative to a moving, untracked platform is "
        "unknown; QC contact_rule); the "
        "trochanteric height, where measured, was taken above the same floor; a "
        "frame whose height or speed was unknown kept a foot "
        "whose markers were seen. The base of support of each frame was made of the markers of "
        "the feet in contact only (a foot in the air during a step or a lift-off was not "
        "support): along the analysed axis it was bounded by their extremes, "
        "MoS = min(b_max − χ, χ − b_min) (the thesis' definition, of the contact feet), and "
        "MoS_hull was the signed distance from the xCoM (x, y) to the boundary of the "
        "horizontal convex hull of the same markers (positive inside, negative outside; missing "
        "where the hull had no area), reported as its whole-trial minimum and the time of it, "
        "its minimum in the analysis window and its value at MoS_peak.",
        "Platform (in marker sets with platform markers; else the lab floor): its point was the "
        "centroid of its marker cluster, the markers' mean where all were seen; where a marker's "
        "gap was left unfilled, a least-squares rigid fit (Kabsch) of the cluster's median layout "
        "to the 3 or more markers seen, a translation-only estimate (the cluster at the layout's "
        "orientation) from 1 or 2, and missing from none (frames counted in the QC table); the "
        "point was then filtered as the markers were.",
        force_plate_methods(cfg["force_plates"]),
        f"Perturbation onset: the platform was taken to move once its speed exceeded "
        f"{sta['onset_threshold_m_s']:g} m/s, and the onset was the zero crossing of a line fitted to its "
        f"speed between {sta['onset_fit_fractions'][0]:g} and {sta['onset_fit_fractions'][1]:g} of the "
        f"peak, the largest speed within {sta['onset_peak_window_s']:g} s of that threshold crossing "
        f"(constant-acceleration rise; missing samples were skipped, never read as rest, and an onset "
        f"they hid was an error); the analysis window was "
        f"{sta['window_s']:g} s from onset, clipped to the trial (flagged window_complete). "
        + _event_methods(sta.get("events") or {}) + " MoS_peak definitions reported: "
        f"{', '.join(sta['mos_peak_definitions'])}; statistics used "
        f"{cfg['statistics']['mos_peak_definition']}.",
        f"Statistics: per direction, one-way repeated-measures ANOVA (factor model), Mauchly's test "
        f"(level {cfg['statistics'].get('sphericity_alpha', 0.05):g}), "
        f"Greenhouse–Geisser correction policy '{cfg['statistics']['sphericity_correction']}', "
        f"Holm-adjusted p across the family of all direction × outcome ANOVAs (p_holm, beside each "
        f"test's own p), "
        + ("r averaged over trials and participants and tested on Fisher's z scale (artanh r), "
           "back-transformed for the tables, "
           if cfg["statistics"].get("r_average", "fisher_z") == "fisher_z" else
           "r averaged and tested as it is (the thesis), ") +
        f"Bonferroni-adjusted paired t-tests, α = {cfg['statistics']['alpha']:g}.",
    ]
    if ocp:
        o, f, hip = ocp["ocp"], ocp["fsr"], ocp["joints"]["hip"]["peak_torque_Nm_per_kg"]
        paras.append(
            f"Feasible stability regions: trapezoidal direct collocation with {o['n_nodes']} nodes and a "
            f"free final time in [{o['tf_bounds_s'][0]:g}, {o['tf_bounds_s'][1]:g}] s, solved by IPOPT "
            f"(tol {o['ipopt']['tol']:g}, max {o['ipopt']['max_iter']} iterations"
            + (f", at most {o['ipopt']['max_resto_iter']} successive restoration iterations"
               if "max_resto_iter" in o["ipopt"] else "")
            + f") with exact derivatives (CasADi); {f['starts_per_point']} starts per point (both NLP "
            f"structures, lift-off at t0 and a double-support phase, counted) with warm starts along "
            f"c̄; c̄ grid "
            f"S {f['cbar_S']}, S′/S″ {f['cbar_single']}, perturbations {f['cbar_perturbation']}; peak hip "
            f"torque {hip['positive']:g} (abduction) / {hip['negative']:g} (adduction) N·m/kg. A point "
            "that failed is reported as failed and left out of the continuous FSR.")
        guess = cfg.get("fsr", {}).get("trial_guess")
        if guess:
            paras[-1] += (f" As in the thesis, the first start of every point was a counterbalance "
                          f"trial ({guess['participant']}, {guess['trial']}: frontal-plane posture "
                          f"over {guess.get('duration_s', 1.0):g} s from the perturbation onset) "
                          "resampled to the mesh.")
        lat = cfg.get("lateral", {})
        paras.append(
            "Adjusted lateral MoS: large leftward perturbations were classified as ΔBoS when the "
            f"right BoS boundary moved more than {lat.get('strategy_threshold_m', 0.05):g} m "
            "(relative to the platform) from its mean over the "
            f"{lat.get('strategy_baseline_s', 0.1):g} s before onset within the analysis window, "
            "else fBoS; P1 (platform speed first at half its peak) and P2 (peak speed) were taken "
            "inside the analysis window.")
        paras.append(lateral_statistics_text(cfg))
        rules = cfg.get("fsr", {}).get("start_states", [f.get("start_state", "free")])
        used = cfg.get("lateral", {}).get("fsr_start_state", f.get("start_state", "free"))
        paras.append(
            "Start-state rule. The thesis fixes only the initial posture, q(t0) = q_ref; the initial "
            "velocities are free. For points that start in double support (S, Pmid, Ppeak) and release "
            "the left foot at t0, that lets the planted foot start sliding or rolling at any speed. "
            "The rules: free (velocities free, the thesis), lift_only (the left foot may "
            "only leave the platform upward: no horizontal sole velocity relative to the platform and "
            "neither sole edge moving down at t0) and foot_at_rest (J(q) q̇ = 0: the foot at rest on "
            "the platform). A double-support phase always starts with the foot at rest; S′ and S″ start "
            f"in single support, where no rule applies. Computed: {', '.join(rules)}; the adjusted "
            f"lateral MoS, Table 6.3 and the mixed ANOVAs use '{used}'; the sensitivity table gives "
            "Table 6.3 under every rule computed.")
        surface = cfg.get("fsr", {}).get("surface", {})
        if surface.get("enabled") and "surface" in f:
            paras.append(
                "Time-resolved FSR (beyond the thesis, which solved P1 and P2 only): the perturbation "
                f"FSR at every {f['surface']['step_s']:g} s of the platform waveform from its onset to "
                "the end of the deceleration (P1 and P2 among the instants), each instant its own "
                "condition (the platform at that instant's velocity, then the rest of the waveform), "
                f"at the c̄ of the perturbation grid, under the rule(s) {', '.join(surface['start_states'])}. "
                "P1 and P2 are solved exactly as Pmid and Ppeak; every other instant belongs to the "
                "nearer of the two and is warm-started along t from its neighbour nearer it "
                f"({f['surface']['starts_per_point']} starts per point, the first the previous "
                "instant's solution). The surface is a PCHIP in c̄ at every instant and then in t, "
                "undefined around failed points. ξ(t) is evaluated at every frame of every large "
                "leftward trial from the onset to the end of the window, at the trial's platform "
                "time: its onset, P1 and P2 mapped onto the model waveform's (piecewise linear), then "
                "the trial's own clock up to the end of the deceleration, after which the platform is "
                "at rest (the surface's last instant).")
        if cfg.get("fsr", {}).get("subject_specific", {}).get("enabled"):
            paras.append(
                "Subject-specific FSRs (beyond the thesis, which used one 1.80 m / 75 kg body): the "
                "six-body model scaled to each participant — height and mass from the participant "
                "sheet (every Winter length fraction scales with height, every mass, peak torque "
                "and stiffness with mass), the legs' length from the trochanteric height the trial "
                "chain used, the hip width from the stance BoS width before the onset (median over "
                "the participant's large leftward trials; the model's ankles stand under its hips, "
                "so ℓ_B = hip width + one foot width), c_z scaled with height, and the "
                "participant's own ω0 — with S, Pmid and Ppeak solved as for the generic model "
                "(same grid, starts and initial guesses). ξ at P1/P2 with the participant's own FSR "
                "is compared with ξ with the generic one, and the mixed ANOVA is repeated.")
        paras.append("Modelling and solver choices that the thesis does not state (named parameters "
                     "of the model file, with the values of this run): " + "; ".join(
                         f"{text} ({value})" for text, value in fsr_choices(ocp)) + ".")
    return paras


def lateral_statistics_text(cfg: dict) -> str:
    """Methods paragraph of the Study 2 statistics: mixed ANOVA, post hoc families, LMM."""
    st, lat = cfg["statistics"], cfg.get("lateral", {})
    lmm = lat.get("lmm", {})
    method = {"reml": "restricted maximum likelihood (REML)",
              "ml": "maximum likelihood (ML)"}[lmm.get("method", "reml")]
    nested = lmm.get("random_effects", "participant_and_case") == "participant_and_case"
    rule = lat.get("outlier_rule")
    outliers = (f"outlier rule |z| > {rule['k']:g} within each strategy × FSR-model cell (a flagged "
                "case removed from every cell)" if rule and rule.get("method") == "z"
                else "no outlier rule")
    return (
        "Study 2 statistics, per perturbation event (P1, P2): a mixed-design ANOVA of ξ (within: FSR "
        "model; between: strategy) on the case means (trials averaged per participant × strategy × "
        "FSR model; a participant who used both strategies contributes one case per strategy, as in "
        "the thesis, and the ANOVA treats the two as independent), type III sums of squares, "
        f"Greenhouse–Geisser policy '{st['sphericity_correction']}' (Mauchly level "
        f"{st.get('sphericity_alpha', 0.05):g}), {outliers}; quiet stance: a one-way "
        "repeated-measures ANOVA. Post hoc tests (after a significant effect only) are "
        "Bonferroni-adjusted over one family per effect: the FSR-model main effect over its pairs of "
        "FSR models; the interaction's simple effects (pairs of FSR models within each strategy) over "
        "all pairs in all strategies together (2 strategies × 3 pairs = 6 per event), not per "
        "strategy; the raw p is kept beside the adjusted one. Beside the ANOVA, a linear mixed model "
        f"of the same case means, fitted by {method} with statsmodels MixedLM: ξ ~ FSR model × "
        "strategy with sum-to-zero contrasts and a random intercept per participant"
        + (", with a random intercept per case nested in it (the FSR models of a case share its "
           "trials), " if nested else ", ")
        + "so that a participant with both strategies is one person with two correlated cases; each "
        "term is tested by a Wald χ² of its coefficients (type III; asymptotic, with no small-sample "
        "degrees of freedom, so its p is optimistic with few participants), and the random "
        "intercepts assume equal variances of the FSR models (no sphericity correction). A model "
        "that cannot be fitted is reported as not estimable with the reason; a variance estimated "
        f"at 0 marks a boundary fit. α = {st['alpha']:g}.")


def _dismissal(rule: dict | None) -> str:
    if not rule:
        return ""
    return (f"; a start whose constraint violation has not reached {rule['violation_below']:g} "
            f"within {rule['after_iterations']} iterations is dismissed as failed")


def fsr_choices(ocp: dict) -> list[tuple[str, str]]:
    """(what, value) of each FSR choice beyond the thesis, from the run's model file."""
    o, f = ocp["ocp"], ocp["fsr"]
    vmax = o.get("joint_velocity_max_rad_s")
    return [
        ("relative joint angular velocity bound, against sub-mesh spinning of the 1 kg foot",
         f"joint_velocity_max_rad_s = {vmax:g} rad/s" if vmax else "joint_velocity_max_rad_s = none"),
        ("effort and excitation-smoothness regularisers added to the objective, which alone leaves "
         "the motion undetermined", f"effort_weight = {o.get('effort_weight', 0):g}, "
                                    f"smoothness_weight = {o.get('smoothness_weight', 0):g}"),
        ("terminal condition", f"fsr.terminal = {f.get('terminal', 'thesis')}"),
        ("start-state rule of a single solve (the workflow solves fsr.start_states)",
         f"fsr.start_state = {f.get('start_state', 'free')}"),
        ("double-support phase of free duration before lift-off, as a second NLP structure",
         f"{o.get('ds_phase_starts', 1)} start(s) per point, duration "
         f"[{o.get('ds_min_duration_s', 0.02):g}, {o.get('ds_max_duration_s', 0.3):g}] s, "
         f"{o.get('ds_intervals', 3)} mesh intervals, at most {o.get('ds_phase_max_iter') or o['ipopt']['max_iter']} "
         "iterations" + _dismissal(o.get("ds_phase_dismissal"))),
        ("Baumgarte stabilisation of the double-support constraint",
         f"baumgarte_per_s = {o.get('baumgarte_per_s', 0):g} 1/s"),
        ("foot clearance after lift-off ramped in", f"clearance_time_constant_s = "
                                                     f"{o.get('clearance_time_constant_s', 0):g} s"),
        ("left-foot CoP kept inside the foot in double support",
         f"left_foot_cop_in_ds = {o.get('left_foot_cop_in_ds', True)}"),
        ("initial activations", f"initial_activation = {o.get('initial_activation', 'free')}"),
        ("continuous FSR through the converged points (the thesis: a cubic spline); never across "
         "a failed point or beyond the converged c̄",
         f"continuous_interpolant = {f.get('continuous_interpolant', 'pchip')}"),
        ("trunk CoM height", f"hat_com_mode = {ocp.get('hat_com_mode', 'match_com_height')}"),
        ("ω0 of the FSR boundaries ċ/ω0", f"body.omega0_rule = {ocp['body'].get('omega0_rule', 'stated')}, "
                                          f"ω0 = {omega0_per_s(ocp):.3f} 1/s"),
    ]


def _sha256(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def provenance(cfg: dict, input_files: list[Path]) -> dict:
    versions = {}
    for name in ["stabmargin", *PINNED]:
        try:
            versions[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            versions[name] = "not installed"
    return {"date": datetime.now(timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
            "python": platform.python_version(), "machine": f"{platform.system()} {platform.machine()}",
            "config_hash": config_hash(cfg), "versions": versions,
            "inputs": [{"file": str(p), "sha256": _sha256(p)} for p in input_files if p.is_file()]}


def _collect(results: Path, out: Path) -> dict[str, list[Item]]:
    sections: dict[str, list[Item]] = {"study1": [], "study2": [], "qc": []}
    assets = out / "assets"
    for rel, (section, title, caption) in ARTEFACTS.items():
        src = results / rel
        if not src.is_file():
            continue
        exports = []
        for suffix in EXPORT_SUFFIXES:
            sibling = src.with_suffix(suffix)
            if sibling.is_file():
                dest = assets / rel.replace("/", "_").rsplit(".", 1)[0]
                dest = dest.with_suffix(suffix)
                dest.parent.mkdir(parents=True, exist_ok=True)
                shutil.copyfile(sibling, dest)
                exports.append((suffix[1:].upper(), dest.relative_to(out).as_posix()))
        main = next(e for e in exports if e[0] == src.suffix[1:].upper())
        item = Item(title, caption, "figure" if src.suffix == ".svg" else "table", main[1], exports=exports)
        if item.kind == "table":
            try:
                table = pd.read_csv(src)
            except pd.errors.EmptyDataError:  # a table with no rows and no header
                continue
            if table.empty:
                continue
            item.html = table.to_html(index=False, na_rep="–", classes="data",
                                                 float_format=lambda v: f"{v:.4g}")
        sections[section].append(item)
    sections["plates"] = [Item(p["title"], p["caption"], "figure", p["src"], exports=p["exports"])
                          for p in plate_panels(results, out)]
    return sections


def _recordings(reports: Path, out: Path) -> list[dict]:
    found = []
    for index in sorted((reports / "recordings").glob("*/index.json")):
        for rec in json.loads(index.read_text())["recordings"]:
            path = index.parent / rec["file"]
            if path.is_file():
                found.append({**rec, "href": Path(path).relative_to(out).as_posix()})
    return found


def build_report(cfg: dict, results_dir: str | Path, reports_dir: str | Path,
                 input_files: list[Path] | None = None) -> Path:
    """Write ``<reports_dir>/index.html`` and its assets; returns the index path."""
    results, out = Path(results_dir), Path(reports_dir)
    out.mkdir(parents=True, exist_ok=True)
    model = SegmentModel.from_yaml(cfg["segment_model"])
    # the model file the run used (config/ocp_model.yaml with the run's fsr.overrides)
    ocp_path = results / "fsr" / "ocp_model.resolved.yaml"
    ocp = yaml.safe_load(ocp_path.read_text()) if cfg["fsr"].get("enabled") and ocp_path.is_file() else None
    env = jinja2.Environment(loader=jinja2.FileSystemLoader(TEMPLATES), autoescape=True)
    page = env.get_template("report.html.j2").render(
        cfg=cfg, simulated=cfg["dataset"]["simulated"], methods=methods_text(cfg, model, ocp),
        sections=_collect(results, out), recordings=_recordings(out, out),
        provenance=provenance(cfg, input_files or []),
        config_yaml=yaml.safe_dump(cfg, sort_keys=False))
    return write_text_atomic(page, out / "index.html")
