# Vicon Nexus 1.4's CentreOfMass output, for checking the Plug-in Gait joint centres against
# files processed by that version (BTKData's): not a physical CoM, not used by any configuration.
name: plugin_gait_nexus14_origins
extends: plugin_gait.yaml
source: >-
  Dempster's masses as Plug-in Gait applies them, each placed at its segment's origin (pelvis at
  mid-ASIS, femur at the knee centre, tibia and foot at the ankle centre, humerus at the elbow
  centre, radius at the wrist centre, hand at its end, thorax at its origin by CLAV, head at the
  front head markers' midpoint): what Vicon Nexus 1.4.116 wrote as CentreOfMass — reproduced to
  0.05 mm from the segment outputs of both BTKData Nexus 1.4 files
  (tests/unit/test_plugin_gait_com.py).
segments:
  pig_o_pelvis:      {proximal: pig_pelvis_origin, distal: pig_pelvis_origin, mass_fraction: 0.142, com_fraction: 0.0}
  pig_o_femur_left:  {proximal: pig_knee_left,  distal: pig_knee_left,  mass_fraction: 0.100, com_fraction: 0.0}
  pig_o_femur_right: {proximal: pig_knee_right, distal: pig_knee_right, mass_fraction: 0.100, com_fraction: 0.0}
  pig_o_shank_foot_left:  {proximal: pig_ankle_left,  distal: pig_ankle_left,  mass_fraction: 0.061, com_fraction: 0.0}
  pig_o_shank_foot_right: {proximal: pig_ankle_right, distal: pig_ankle_right, mass_fraction: 0.061, com_fraction: 0.0}
  pig_o_humerus_left:  {proximal: pig_elbow_left,  distal: pig_elbow_left,  mass_fraction: 0.028, com_fraction: 0.0}
  pig_o_humerus_right: {proximal: pig_elbow_right, distal: pig_elbow_right, mass_fraction: 0.028, com_fraction: 0.0}
  pig_o_radius_left:   {proximal: pig_wrist_left,  distal: pig_wrist_left,  mass_fraction: 0.016, com_fraction: 0.0}
  pig_o_radius_right:  {proximal: pig_wrist_right, distal: pig_wrist_right, mass_fraction: 0.016, com_fraction: 0.0}
  pig_o_hand_left:     {proximal: pig_hand_end_left,  distal: pig_hand_end_left,  mass_fraction: 0.006, com_fraction: 0.0}
  pig_o_hand_right:    {proximal: pig_hand_end_right, distal: pig_hand_end_right, mass_fraction: 0.006, com_fraction: 0.0}
  pig_o_thorax:      {proximal: pig_thorax_origin, distal: pig_thorax_origin, mass_fraction: 0.355, com_fraction: 0.0}
  pig_o_head:        {proximal: pig_head_front,    distal: pig_head_front,    mass_fraction: 0.081, com_fraction: 0.0}
variants:
  PiG_origins:
    description: Plug-in Gait's masses at the segment origins (Vicon Nexus 1.4's CentreOfMass)
    segments: [pig_o_pelvis, pig_o_femur_left, pig_o_femur_right, pig_o_shank_foot_left,
               pig_o_shank_foot_right, pig_o_humerus_left, pig_o_humerus_right,
               pig_o_radius_left, pig_o_radius_right, pig_o_hand_left, pig_o_hand_right,
               pig_o_thorax, pig_o_head]
