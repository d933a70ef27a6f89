# Sensitivity analysis of Study 2 (merge over config/config.yaml):
#   snakemake --cores 2 --configfile config/config.yaml config/config.hip_abduction_1_8.yaml
# With the thesis' hip-abduction strength (1.29 N·m/kg) the six-body model cannot hold a LEVEL
# pelvis in right single stance (that needs ~1.69 N·m/kg with Winter's segment masses); a tilted
# stance within every range exists, and under the start-state rule foot_at_rest the points at
# small c̄ fail (see config/ocp_model.yaml). This run raises the peak hip abduction torque to
# 1.8 N·m/kg and leaves everything else as the thesis has it.
fsr:
  overrides:
    joints.hip.peak_torque_Nm_per_kg.positive: 1.8
results_dir: results/hip_abduction_1_8
reports_dir: reports/hip_abduction_1_8
