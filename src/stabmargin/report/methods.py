"""The report's methods text, generated from the configuration a run actually used (and the
resolved FSR model file): one paragraph per stage, every modelling choice with its value."""
from __future__ import annotations

from stabmargin.fsr.rules import omega0_per_s
from stabmargin.kinematics.segments import SegmentModel
from stabmargin.report.plates import force_plate_methods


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
