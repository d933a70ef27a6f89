# Six-body frontal-plane counterbalance model of Study 2 (Inkol 2018, Table 6.1, App. 9.2-9.3;
# spec study2-lateral-fsr.md) and the settings of the FSR optimal control problems.
# SI units throughout. Segment properties are DERIVED in code (stabmargin.fsr.model.derive_segments)
# from the Winter fractions below, so a user edits fractions, not numbers that could drift apart.
# The derived values for H = 1.80 m, m_B = 75 kg are quoted in comments for the reader.
name: inkol2018_counterbalance_1p80m_75kg
version: 1

body:
  height_m: 1.80
  mass_kg: 75.0
  platform_mass_kg: 108.0
  gravity_m_s2: 9.81
  com_height_m: 1.01          # Table 6.1 c_z at cbar = 0.5; also sets the joint stiffnesses
  # omega0 expresses FSR boundaries as cdot/omega0 (m). omega0_rule: stated (omega0_per_s, the
  # thesis' Table 6.1 value, which is not derived from the other numbers), leg_factor
  # (sqrt(g / (omega0_leg_factor x greater-trochanter height)) = 2.77 1/s: the rule the lateral
  # analysis applies to each participant) or com_height (sqrt(g / com_height_m) = 3.12 1/s).
  # The derived rules follow fsr.overrides of the body; under stated, overriding the body
  # (height, CoM height, g) without body.omega0_per_s is an error, not a stale omega0. Every FSR
  # row records the value used.
  omega0_rule: stated
  omega0_per_s: 2.74
  omega0_leg_factor: 1.34

# Winter (2009) Fig. 4.1 height fractions and Table 4.1 (Dempster) segment data.
winter:
  greater_trochanter_height_frac: 0.530   # hip joint centre taken at the greater trochanter
  knee_height_frac: 0.285                 # femoral condyles: thigh / shank boundary
  ankle_height_frac: 0.039                # ankle joint centre; also the left-foot length (ankle->sole)
  foot_width_frac: 0.055                  # Table 6.1 single foot width, 0.099 m
  pelvis_width_frac: 0.191                # Table 6.1 hip joint centre distance, 0.344 m (0.3438)
  thigh: {mass_frac: 0.100, com_frac_prox: 0.433, rgyr_frac_com: 0.323}
  shank: {mass_frac: 0.0465, com_frac_prox: 0.433, rgyr_frac_com: 0.302}
  foot: {mass_frac: 0.0145}
  hat: {mass_frac: 0.678, com_frac_gt_to_gh: 0.626, shoulder_height_frac: 0.818}
# Derivation (done in derive_segments, numbers for H = 1.80 m, m_B = 75 kg):
# * leg (bodies 3, 5) = thigh + shank, m = 0.1465 m_B = 10.99 kg, length ankle->hip
#   l3 = l5 = (0.530 - 0.039) H = 0.8838 m. Thigh CoM height 0.530H - 0.433*(0.245H) = 0.4239H,
#   shank CoM height 0.285H - 0.433*(0.246H) = 0.1785H; combined 0.3460H = 0.6228 m, so
#   lc3 (from the right ankle) = 0.5526 m and lc5 (from the left hip) = 0.3312 m.
#   I3 = I5 = sum m_s (rg_s L_s)^2 + m_s d_s^2 (Winter radii of gyration about the segment CoM,
#   applied to the AP axis, plus Steiner to the combined CoM) = 0.679 kg m^2.
# * feet (bodies 2, 6): m = 0.0145 m_B = 1.0875 kg. In the frontal plane the foot is a uniform box
#   foot width (0.099 m) x ankle height (0.0702 m): l6 = 0.0702 m, lc6 = l6/2, I6 = m(w^2+h^2)/12
#   = 1.33e-3 kg m^2 (Winter's foot radius of gyration refers to foot length, i.e. sagittal).
# * HAT box (body 4): m = 0.678 m_B = 50.85 kg; width = pelvis width l4 = 0.3438 m, height =
#   hip-to-vertex (1 - 0.530) H = 0.846 m; I4 = m (w^2 + h^2)/12 = 3.53 kg m^2 (about its CoM).
#   lc4,3 = l4/2 (left-right symmetric). lc4,2 (CoM height above the hip line): see hat_com_mode.
hat_com_mode: match_com_height
# match_com_height (default): lc4,2 is chosen so that the whole-body CoM at the upright cbar = 0.5
#   posture is exactly com_height_m (1.01 m) -> lc4,2 = 0.2650 m. This reproduces the thesis'
#   stated c_z, which Winter's HAT CoM alone does not.
# winter: HAT CoM at 0.626 of greater trochanter -> glenohumeral (0.818 H) -> lc4,2 = 0.3245 m,
#   whole-body CoM height 1.050 m (4 cm above Table 6.1).

joints:
  # relative angle sign: + = ankle eversion / hip abduction (both sides, see model.py)
  ankle:
    stiffness_frac_mgcz: 0.05     # K_A = 0.05 m_B g c_z = 37.2 N m/rad
    damping_Nms_per_rad: 1.5
    peak_torque_Nm_per_kg: {positive: 0.43, negative: 0.35}   # eversion, inversion (x m_B)
    range_rad: {positive: 0.34, negative: 0.63}               # eversion, inversion
  hip:
    stiffness_frac_mgcz: 0.025    # K_H = 18.6 N m/rad
    damping_Nms_per_rad: 3.33
    peak_torque_Nm_per_kg: {positive: 1.29, negative: 0.75}   # abduction, adduction
    # NB: 1.29 N m/kg (96.75 N m) cannot hold a LEVEL pelvis in right single stance with this
    # anthropometry (that needs 126.6 N m = 1.69 N m/kg: HAT 85.8 + left leg 37.1 + foot 3.7),
    # but a static single stance within every range of motion and torque limit exists, e.g. the
    # stance leg everted 0.22 rad with the hip line tilted 0.13 rad, every joint >= 0.1 rad
    # inside its range (tests/unit/fsr/test_static_stance.py). (The least-activation stance that the initial guesses aim at leans to the hip
    # limits only because leaning further costs less activation.) What makes small cbar fail is
    # the start-state rule foot_at_rest (fsr.start_state), not the hip strength.
    range_rad: {positive: 0.71, negative: 0.45}               # abduction, adduction

activation:
  t_act_s: 0.015
  t_deact_s: 0.060
  eta: 0.1        # thesis value; De Groote et al. (2016) use ~10 (sharper act/deact switch)

perturbation:     # leftward square-wave platform acceleration
  acceleration_m_s2: 2.9
  peak_velocity_m_s: 0.87
  # Pmid starts at v = peak/2 mid-acceleration, Ppeak at v = peak (deceleration onset)

ocp:
  n_nodes: 29
  tf_bounds_s: [0.5, 2.0]
  # Double -> single support: every point that starts with the left foot down is solved as
  # (a) lift-off at t0 (allowed only if the released foot does not accelerate into the floor,
  # the thesis' lambda_z < 0 switch) and (b) a double-support phase of free duration in
  # [ds_min, ds_max] ending in lift-off; the better converged solution is kept.
  ds_intervals: 3            # mesh intervals of the double-support phase in (b)
  ds_min_duration_s: 0.02
  ds_max_duration_s: 0.3     # and never past (first platform event - 0.02 s)
  ds_phase_starts: 1         # of a point's starts, this many go to (b), warm-started from the best (a)
  # Iteration cap of (b), below ipopt.max_iter: a start that has not converged by then is
  # dismissed as failed. In the three-rule run of 2026-12-18 (45 point-rules) the 12 converged
  # (b) starts needed 51-125 iterations, the 27 failed ones ran 173-400 (at the small cbar where
  # a foot at rest at t0 cannot be unloaded in time) and none beat (a): (b) took 40 % of the
  # solver time. null: ipopt.max_iter.
  ds_phase_max_iter: 150
  # Dismissal of a hopeless (b) start (fsr/progress.py): stopped when its constraint violation
  # has not once fallen to violation_below within after_iterations. On 2026-12-18 the 12
  # converged (b) starts of S, Pmid, Ppeak (rules free, foot_at_rest) were all <= 0.014 by
  # iteration 30, the 18 failed ones never below 8.5. null: no dismissal.
  ds_phase_dismissal: {after_iterations: 30, violation_below: 1.0}
  baumgarte_per_s: 10.0      # DS acceleration-level constraint stabilisation (0 = none)
  foot_clearance_m: 0.001
  # After lift-off the 1 mm clearance is required as clearance*(1 - exp(-(t - t_lift)/tau)):
  # >= 0 (no penetration) at once, 0.95 mm after 3 tau. 0 = full clearance from the 2nd node.
  clearance_time_constant_s: 0.03
  com_margin_m: 0.001        # terminal CoM inside the right foot by >= this
  cop_margin_m: 0.0001       # right-foot CoP inside the foot by >= this
  ankle_distance_min_m: 0.20
  left_foot_cop_in_ds: true  # left-foot contact torque limited by its CoP inside the foot
  # Regularisers. The thesis objective (initial velocity only) leaves the rest of the motion
  # undetermined: a singular reduced Hessian makes IPOPT stall. A small effort and excitation
  # smoothness term (objective is ~1 m/s; these add < 2e-3) makes solutions unique and removes
  # bang-bang chatter between nodes. Set both to 0 for the pure thesis objective.
  effort_weight: 1.0e-3        # x mean(u^2)
  smoothness_weight: 1.0e-3    # x mean((u_k+1 - u_k)^2)
  # Relative joint angular velocity bound (rad/s). Not in the thesis: without it the 1 kg left
  # foot (I ~ 3e-3 kg m^2, 12000 rad/s^2 at peak ankle torque) is spun at ~400 rad/s between
  # nodes and its discretised centripetal force "stops" 3 m/s of CoM velocity. 10 rad/s is a
  # generous physiological limit; null disables it.
  joint_velocity_max_rad_s: 10.0
  initial_activation: free     # free (thesis: only q(t0) fixed) or zero
  ipopt:
    tol: 1.0e-8
    constr_viol_tol: 1.0e-9
    acceptable_iter: 0       # no "acceptable" early exit: only Solve_Succeeded counts
    # Iteration caps, reproducible (no wall-clock limits). Of 137 converged starts in three
    # full runs (2026-12-17) all needed <= 158 iterations but one (S cbar=0.5 from its
    # neighbour, 355); failing starts ran to 600 at up to 70 ms/iteration.
    max_iter: 400
    # A start that spends more than 50 successive iterations in IPOPT's restoration phase
    # (minimising constraint violation: the NLP looks locally infeasible) ends as failed.
    # Same converged points and boundaries as without it; 20 % less wall time in the benchmark.
    max_resto_iter: 50
    mu_strategy: adaptive
    # Linear solver: IPOPT's default, MUMPS. The KKT matrix (1674 x 1674, 21k nonzeros, 44k in
    # its factor at N = 29, ~1.2 Mflop) is overhead-bound: MUMPS takes 0.73 s of a 1.2 s solve
    # (96 factorizations, 178 back-solves); MKL Pardiso on the same matrix 2.3 ms a factorization
    # and 0.76 ms a solve (<= 1.4x per iteration). SPRAL, also built into this IPOPT, was 2-6x
    # slower per solve (2026-12-17); HSL's MA27/MA57 would be loaded at run time from libhsl.so,
    # which no reachable registry has.
    print_level: 0

fsr:
  # Start-state rule: what the left foot may do at t0 when a point that starts in double support
  # (S, Pmid, Ppeak) releases it at once. The thesis fixes only q(t0) = q_ref; its velocities
  # are free. The rule changes the boundary at small cbar (see the report's sensitivity table):
  #   free          velocities free (the thesis): the planted foot may start sliding or rolling;
  #   lift_only     the foot may only leave upward: sole velocity relative to the platform has
  #                 no horizontal part, neither sole edge moves down (no roll into the floor);
  #   foot_at_rest  J(q) qdot = 0: the foot is at rest on the platform at t0.
  # A double-support phase (ds_phase_starts) always starts with the foot at rest. S' and S''
  # start in single support: the rule does not apply. The workflow solves every rule (its
  # fsr.start_states) and the lateral MoS uses one (lateral.fsr_start_state).
  start_state: free
  # Terminal condition, besides the CoM inside the stance foot by com_margin_m:
  #   thesis       CoM velocity and acceleration equal to the platform's at tf (one instant);
  #   static_hold  every joint at rest (rates and accelerations zero) and the activations steady
  #                (u = a): a posture the torques can hold, not only a CoM momentarily at rest.
  terminal: thesis
  cbar_S: [0.0, 0.25, 0.50, 0.75, 1.00]
  cbar_single: [1.00, 1.25, 1.50]
  cbar_perturbation: [0.0, 0.25, 0.50, 0.75, 1.00]
  starts_per_point: 3        # solves per point, both structures (a) and (b) counted
  sweep_seed_cbar: 1.0       # warm-start sweep starts here and moves away (then a retry pass)
  continuous_step: 0.01
  # Continuous FSR through the converged points: pchip (shape-preserving piecewise-cubic
  # Hermite; a not-a-knot cubic through 4-5 points can overshoot between them) or cubic (the
  # thesis' cubic spline). Never across a failed point, never extrapolated.
  continuous_interpolant: pchip
  workers: 2
  seed: 0
  # Time-resolved FSR (beyond the thesis; workflow switch fsr.surface.enabled): the perturbation
  # FSR at instants of the platform waveform from its onset to the end of the deceleration
  # (every step_s, with the instants of P1 and P2 always among them), upper boundary at each c̄
  # of cbar_perturbation. P1 and P2 are solved exactly as Pmid and Ppeak; every other instant
  # belongs to the nearer of the two and is warm-started along t from its neighbour nearer it
  # (one chain per anchor), with starts_per_point solves per point (both NLP structures
  # counted, as fsr.starts_per_point; the first is the previous instant's solution).
  surface:
    step_s: 0.05
    starts_per_point: 2
