# Reduced configuration of the main job for CI and tests: 3 simulated participants, a coarse FSR.
# Merged over config/config.yaml (snakemake --configfile config/config.yaml config/config.ci.yaml).
dataset:
  simulated: true
  root: results/ci/cohort
  participants: results/ci/cohort/participants.tsv
  trials: results/ci/cohort/trials.tsv
cohort:
  seed: 2018
  n_participants: 3
results_dir: results/ci
reports_dir: results/ci/reports
fsr:
  # coarse FSR: two c̄ per condition, one start per point
  overrides:
    fsr.cbar_S: [0.75, 1.0]
    fsr.cbar_single: [1.0]
    fsr.cbar_perturbation: [0.75, 1.0]
    fsr.starts_per_point: 1
    fsr.surface.step_s: 0.15   # the time-resolved FSR at 5 instants (P1, P2 among them)
  # The thesis' initial guess: a counterbalance (fBoS) trial of the cohort resampled to each mesh
  # (with seed 2018, P01 counterbalances in left_large_1). With one start per point it is the
  # only start, so the reduced run checks that this guess alone converges.
  trial_guess: {participant: P01, trial: left_large_1}
