# OptiTrack Motive "Conventional Full Body (39)" skeleton, with the medial markers labs add to it.
#
# Where the labels come from:
# - Conventional Full Body (39) is Motive's Plug-in Gait-compatible full-body marker set
#   (OptiTrack documentation, Markersets > Full Body > Conventional (39), Motive 3.x; its
#   Conventional Lower (16) page models the knee and ankle centres as midpoints of lateral and
#   medial markers). Its 39 markers are Plug-in Gait's 39 full-body markers, and exports carry
#   the Plug-in Gait labels (LFHD RFHD LBHD RBHD, C7 T10 CLAV STRN RBAK, per side SHO UPA ELB FRM
#   WRA WRB FIN, LASI RASI LPSI RPSI, per side THI KNE TIB ANK HEE TOE) — as a public importer of
#   Motive takes documents ("Plug-in-Gait names"); the stored copy of OptiTrack's page did not
#   show its label table, so check your export with `python -m stabmargin inspect`. There are no
#   5th-metatarsal markers (Plug-in Gait's optional LMT5/RMT5).
# - The medial markers are not among the 39: labs add them to the skeleton. The labels below are
#   those of a public lab project exporting Motive Conventional (39) trials with medial markers
#   added, named after the Motive segment that carries them (LUArm, LShin, LFoot) and a number:
#   LUArm_3/RUArm_3 (medial humeral epicondyle), LShin_3/RShin_3 (medial femoral epicondyle),
#   LFoot_3/RFoot_3 (medial malleolus). Not an OptiTrack standard: another lab's added markers
#   may carry other names; map them with the configuration's labels.rename
#   (e.g. {LShin_4: LShin_3}).
#
# Joint centres: where the medial marker is in the file, the knee, ankle and elbow centres are
# the midpoints of the lateral and medial markers (the centre of the epicondyles / malleoli, no
# assumed joint width); without it they fall back to Plug-in Gait's rule (plugin_gait.yaml: the
# lateral marker moved medially by half a typical joint width). Hips: Harrington et al. (2007).
# Motive exports without platform markers: run with stability.velocity_frame: lab and give the
# perturbation onset in the trial sheet (onset_frame) or as a C3D event (stability.events).
name: motive_conventional
description: OptiTrack Motive Conventional Full Body (39; Plug-in Gait labels) with medial elbow, knee and ankle markers (LUArm_3, LShin_3, LFoot_3, ...).
landmarks:
  head_centre:
    alternatives:
      - {mean: [LFHD, RFHD, LBHD, RBHD]}
      - {midpoint: [LFHD, RBHD]}
      - {midpoint: [RFHD, LBHD]}
  neck:           {midpoint: [C7, CLAV]}
  thorax_low:     {midpoint: [T10, STRN]}
  pelvis_centre:  {mean: [LASI, RASI, LPSI, RPSI]}
  hip_left:       {hip_joint_centre: {side: left}}
  hip_right:      {hip_joint_centre: {side: right}}
  hip_mid:        {midpoint: [hip_left, hip_right]}
  shoulder_left:  {offset: {from: LSHO, toward: LELB, distance_m: 0.05}}
  shoulder_right: {offset: {from: RSHO, toward: RELB, distance_m: 0.05}}
  elbow_left:
    alternatives:
      - {midpoint: [LELB, LUArm_3]}
      - {offset: {from: LELB, toward: RELB, distance_m: 0.035}}
  elbow_right:
    alternatives:
      - {midpoint: [RELB, RUArm_3]}
      - {offset: {from: RELB, toward: LELB, distance_m: 0.035}}
  wrist_left:     {midpoint: [LWRA, LWRB]}
  wrist_right:    {midpoint: [RWRA, RWRB]}
  knee_left:
    alternatives:
      - {midpoint: [LKNE, LShin_3]}
      - {offset: {from: LKNE, toward: RKNE, distance_m: 0.05}}
  knee_right:
    alternatives:
      - {midpoint: [RKNE, RShin_3]}
      - {offset: {from: RKNE, toward: LKNE, distance_m: 0.05}}
  ankle_left:
    alternatives:
      - {midpoint: [LANK, LFoot_3]}
      - {offset: {from: LANK, toward: RANK, distance_m: 0.035}}
  ankle_right:
    alternatives:
      - {midpoint: [RANK, RFoot_3]}
      - {offset: {from: RANK, toward: LANK, distance_m: 0.035}}
trochanters: [hip_left, hip_right]   # no trochanter markers: the hip centres stand in
xiphoid: STRN
# lateral BoS edges for the adjusted lateral MoS: without 5th-metatarsal markers the lateral
# malleoli are the feet's most lateral markers
lateral_boundary: {right: RANK, left: LANK}
bos:
  left: [LHEE, LTOE, LANK, LFoot_3]
  right: [RHEE, RTOE, RANK, RFoot_3]
platform: []
