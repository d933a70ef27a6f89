# Main job: generate the bundled simulated cohort and run every stage on it.
# Every key is described (with its default) in workflow/schemas/config.schema.yaml.
dataset:
  simulated: true
  root: data/cohort
  participants: data/cohort/participants.tsv
  trials: data/cohort/trials.tsv
cohort:
  seed: 2018
  n_participants: 10
markerset: config/markersets/thesis.yaml
segment_model: config/segment_models/winter_variants.yaml
preprocessing:
  max_gap_s: 0.1
  cutoff_hz: 6.0
  filter_order: 4
  correct_double_pass: false
stability:
  leg_factor_ap: 1.24
  leg_factor_ml: 1.34
  window_s: 2.0
fsr:
  # The thesis' first initial guess of every FSR point: a counterbalance (fBoS) trial of the data,
  # in the six-body model's coordinates, resampled to each mesh (with seed 2018, P01
  # counterbalances in left_large_1). For other data name one of its large leftward trials, or
  # null to keep the FSR independent of the data.
  trial_guess: {participant: P01, trial: left_large_1}
results_dir: results
reports_dir: reports
