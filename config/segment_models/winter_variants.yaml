# Segment models of Study 1 (Inkol 2018, Table 4.1 / spec study1-com-models.md step 4).
# Each segment: proximal and distal landmark (names from the marker set), mass fraction of body
# mass (Winter 2009, Dempster), CoM location as a fraction of the segment length from proximal.
# A variant lists the segments it keeps; its mass fractions are renormalised to sum to 1 in code,
# so a new variant is a new entry under `variants` and nothing else.
name: winter_1998_13_segment
source: >-
  Winter et al. (1998) 13-segment model with trunk 2 and 3 merged; mass fractions and CoM
  locations from Winter (2009) Table 4.1 (Dempster). Trunk sub-segment CoM fractions: thorax
  portions placed at 1/4 and 3/4 of the neck-to-lower-thorax line, abdomen (trunk 4) at 0.44
  (Winter's abdomen), pelvis midway between pelvis centre and mid hip joint centres.
segments:
  head:            {proximal: neck,         distal: head_centre,   mass_fraction: 0.081, com_fraction: 1.000}
  trunk_1:         {proximal: neck,         distal: thorax_low,    mass_fraction: 0.078, com_fraction: 0.250}
  trunk_2_3:       {proximal: neck,         distal: thorax_low,    mass_fraction: 0.143, com_fraction: 0.750}
  trunk_4:         {proximal: thorax_low,   distal: pelvis_centre, mass_fraction: 0.136, com_fraction: 0.440}
  pelvis:          {proximal: pelvis_centre, distal: hip_mid,      mass_fraction: 0.142, com_fraction: 0.500}
  upper_arm_left:  {proximal: shoulder_left, distal: elbow_left,   mass_fraction: 0.028, com_fraction: 0.436}
  upper_arm_right: {proximal: shoulder_right, distal: elbow_right, mass_fraction: 0.028, com_fraction: 0.436}
  forearm_hand_left:  {proximal: elbow_left,  distal: wrist_left,  mass_fraction: 0.022, com_fraction: 0.682}
  forearm_hand_right: {proximal: elbow_right, distal: wrist_right, mass_fraction: 0.022, com_fraction: 0.682}
  thigh_left:      {proximal: hip_left,     distal: knee_left,     mass_fraction: 0.100, com_fraction: 0.433}
  thigh_right:     {proximal: hip_right,    distal: knee_right,    mass_fraction: 0.100, com_fraction: 0.433}
  shank_foot_left: {proximal: knee_left,    distal: ankle_left,    mass_fraction: 0.060, com_fraction: 0.606}
  shank_foot_right: {proximal: knee_right,  distal: ankle_right,   mass_fraction: 0.060, com_fraction: 0.606}
reference_model: WFM
variants:
  WFM:
    description: Winter full model, 13 segments
    segments: [head, trunk_1, trunk_2_3, trunk_4, pelvis, upper_arm_left, upper_arm_right,
               forearm_hand_left, forearm_hand_right, thigh_left, thigh_right,
               shank_foot_left, shank_foot_right]
  NAr:
    description: no arms
    segments: [head, trunk_1, trunk_2_3, trunk_4, pelvis, thigh_left, thigh_right,
               shank_foot_left, shank_foot_right]
  HTP:
    description: head, trunk and pelvis
    segments: [head, trunk_1, trunk_2_3, trunk_4, pelvis]
  CoMp:
    description: pelvis only
    segments: [pelvis]
