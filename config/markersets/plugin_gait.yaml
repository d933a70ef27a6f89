# Vicon Plug-in Gait full-body marker set. Hip joint centres by the Harrington et al. (2007)
# regression from ASIS/PSIS; knee and ankle centres are the lateral markers moved medially by half
# a typical joint width (no subject knee/ankle widths are in the files); shoulder centres are the
# acromion markers moved toward the elbow; wrist centres the midpoint of the wrist bar.
name: plugin_gait
description: Vicon Plug-in Gait (LFHD/RFHD/LBHD/RBHD, C7, T10, CLAV, STRN, ...).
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
  elbow_left:     {offset: {from: LELB, toward: RELB, distance_m: 0.035}}
  elbow_right:    {offset: {from: RELB, toward: LELB, distance_m: 0.035}}
  wrist_left:     {midpoint: [LWRA, LWRB]}
  wrist_right:    {midpoint: [RWRA, RWRB]}
  knee_left:      {offset: {from: LKNE, toward: RKNE, distance_m: 0.05}}
  knee_right:     {offset: {from: RKNE, toward: LKNE, distance_m: 0.05}}
  ankle_left:     {offset: {from: LANK, toward: RANK, distance_m: 0.035}}
  ankle_right:    {offset: {from: RANK, toward: LANK, distance_m: 0.035}}
trochanters: [hip_left, hip_right]   # no trochanter markers in Plug-in Gait: hip centres stand in
xiphoid: STRN
# lateral BoS edges for the adjusted lateral MoS (c̄ = (c − b_R)/|b_R − b_L|)
lateral_boundary: {right: RMT5, left: LMT5}
bos:
  left: [LHEE, LMT5, LTOE, LANK]
  right: [RHEE, RMT5, RTOE, RANK]
platform: []
