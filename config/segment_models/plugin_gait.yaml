# Vicon Plug-in Gait's whole-body CoM beside the Winter variants of Study 1 (which it extends:
# WFM stays the reference model, WFM/NAr/HTP/CoMp are unchanged). The Plug-in Gait points are
# landmarks `pig_*` of config/markersets/plugin_gait.yaml (kinematics/plugin_gait.py: Davis hip,
# chord-function knee/ankle/elbow/wrist/hand centres from the subject's leg lengths, knee/ankle/
# elbow/wrist widths, hand thickness, shoulder offset and marker diameter — participant sheet,
# else the C3D PROCESSING group).
name: plugin_gait_dempster
extends: winter_variants.yaml
source: >-
  Vicon Plug-in Gait Reference Guide, kinetic modelling: Dempster's (1955) segment masses and
  CoM locations as Plug-in Gait applies them (as tabulated by pyCGM's segments.csv and kinetics.py
  and pyCGM2's bodySegmentParameters, Dempster via Winter 2009 Table 4.1): pelvis 0.142 at 0.895
  of hip-centre midpoint -> L5 (L5 = 0.925 x inter-hip distance above the midpoint along the pelvis
  z axis); femur 0.100 and tibia 0.0465 at 0.433 from the proximal joint centre (0.567 from the
  distal one, PiG's origin); foot 0.0145 at 0.5 of ankle centre -> TOE; humerus 0.028 at 0.436
  from the shoulder centre; radius 0.016 at 0.430 from the elbow centre; hand 0.006 at
  0.506 x 0.75 = 0.3795 of wrist centre -> hand end (Dempster's wrist -> knuckle II at 0.75 of
  the PiG hand length, pyCGM2); thorax 0.355 at 0.63 of C7 -> L5 (C7 moved half a marker
  diameter forward, L5 localised to the thorax: a point fixed in the thorax frame, its
  coordinates the trial's mean; kinematics/plugin_gait.py `thorax_com`); head 0.081 at the centre
  of the four head markers (pyCGM: 0.506 of back -> front head). Against Vicon Nexus 2.6's
  CentreOfMass (pyCGM's movement trial): SD 0.13-0.47 mm per axis, progression removed, mean
  offset <= 3.6 mm (tests/unit/test_plugin_gait_com.py). Vicon Nexus 1.4 computed its
  CentreOfMass differently: see plugin_gait_nexus14.yaml.
segments:
  pig_pelvis:      {proximal: pig_hip_mid,      distal: pig_l5,           mass_fraction: 0.142,  com_fraction: 0.895}
  pig_femur_left:  {proximal: pig_hip_left,     distal: pig_knee_left,    mass_fraction: 0.100,  com_fraction: 0.433}
  pig_femur_right: {proximal: pig_hip_right,    distal: pig_knee_right,   mass_fraction: 0.100,  com_fraction: 0.433}
  pig_tibia_left:  {proximal: pig_knee_left,    distal: pig_ankle_left,   mass_fraction: 0.0465, com_fraction: 0.433}
  pig_tibia_right: {proximal: pig_knee_right,   distal: pig_ankle_right,  mass_fraction: 0.0465, com_fraction: 0.433}
  pig_foot_left:   {proximal: pig_ankle_left,   distal: LTOE,             mass_fraction: 0.0145, com_fraction: 0.5}
  pig_foot_right:  {proximal: pig_ankle_right,  distal: RTOE,             mass_fraction: 0.0145, com_fraction: 0.5}
  pig_humerus_left:  {proximal: pig_shoulder_left,  distal: pig_elbow_left,  mass_fraction: 0.028, com_fraction: 0.436}
  pig_humerus_right: {proximal: pig_shoulder_right, distal: pig_elbow_right, mass_fraction: 0.028, com_fraction: 0.436}
  pig_radius_left:   {proximal: pig_elbow_left,     distal: pig_wrist_left,  mass_fraction: 0.016, com_fraction: 0.430}
  pig_radius_right:  {proximal: pig_elbow_right,    distal: pig_wrist_right, mass_fraction: 0.016, com_fraction: 0.430}
  pig_hand_left:     {proximal: pig_wrist_left,     distal: pig_hand_end_left,  mass_fraction: 0.006, com_fraction: 0.3795}
  pig_hand_right:    {proximal: pig_wrist_right,    distal: pig_hand_end_right, mass_fraction: 0.006, com_fraction: 0.3795}
  pig_thorax:      {proximal: pig_thorax_com,   distal: pig_thorax_com,   mass_fraction: 0.355,  com_fraction: 0.0}
  pig_head:        {proximal: pig_head_centre,  distal: pig_head_centre,  mass_fraction: 0.081,  com_fraction: 0.0}
variants:
  PiG:
    description: Vicon Plug-in Gait, Dempster's 15 segments on PiG's joint centres (Nexus 2)
    segments: [pig_pelvis, pig_femur_left, pig_femur_right, pig_tibia_left, pig_tibia_right,
               pig_foot_left, pig_foot_right, pig_humerus_left, pig_humerus_right,
               pig_radius_left, pig_radius_right, pig_hand_left, pig_hand_right, pig_thorax,
               pig_head]
