# Example on real public Plug-in Gait files (BTKData, BSD-3; see data/real/README.md).
# Perturbation outcomes do not apply to gait; CoM, xCoM, MoS and QC do.
dataset:
  simulated: false
  root: data/real
  participants: data/real/participants.tsv
  trials: data/real/trials.tsv
markerset: config/markersets/plugin_gait.yaml
# the Winter variants of Study 1 (WFM the reference) plus Vicon Plug-in Gait's own CoM (PiG),
# from the subject measurements of the participant sheet or the files' PROCESSING group
# (segment_models/plugin_gait.yaml)
segment_model: config/segment_models/plugin_gait.yaml
fsr:
  enabled: false
results_dir: results/plugin_gait
reports_dir: reports/plugin_gait
stability:
  # these files have no platform markers (walking on the lab floor): CoM velocity in the lab
  velocity_frame: lab
