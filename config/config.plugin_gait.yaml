# Example on real public Plug-in Gait files (BTKData, BSD-3; see data/real/README.md).
# Perturbation outcomes do not apply to gait; CoM, xCoM, MoS and QC do.
dataset:
  simulated: false
  root: data/real
  participants: data/real/participants.tsv
  trials: data/real/trials.tsv
markerset: config/markersets/plugin_gait.yaml
segment_model: config/segment_models/winter_variants.yaml
fsr:
  enabled: false
results_dir: results/plugin_gait
reports_dir: reports/plugin_gait
stability:
  # these files have no platform markers (walking on the lab floor): CoM velocity in the lab
  velocity_frame: lab
