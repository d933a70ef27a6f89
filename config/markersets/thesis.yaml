# Thesis-like marker set (Inkol 2018 after Winter et al. 1998): single markers on anatomical
# landmarks, rigid clusters on pelvis, thighs and feet, medial knee and ankle markers present in
# the static trial only and reconstructed from the clusters in motion trials, base-of-support
# markers (heel, 5th metatarsal head, toe) and four platform markers.
name: thesis
description: Winter-style landmark markers with thigh and foot clusters (simulated cohort).
landmarks:
  head_centre:    {midpoint: [LEAR, REAR]}          # ear canal: Winter's head+neck CoM
  neck:           {midpoint: [C7, CLAV]}
  thorax_low:     {midpoint: [T10, XIPH]}
  pelvis_centre:  {mean: [LASI, RASI, LPSI, RPSI]}
  hip_left:       {hip_joint_centre: {side: left}}
  hip_right:      {hip_joint_centre: {side: right}}
  hip_mid:        {midpoint: [hip_left, hip_right]}
  shoulder_left:  {marker: LSHO}
  shoulder_right: {marker: RSHO}
  elbow_left:     {midpoint: [LELB, LELM]}
  elbow_right:    {midpoint: [RELB, RELM]}
  wrist_left:     {midpoint: [LWRA, LWRB]}
  wrist_right:    {midpoint: [RWRA, RWRB]}
  knee_medial_left:   {cluster: {markers: [LTH1, LTH2, LTH3], calibration_marker: LKNM}}
  knee_medial_right:  {cluster: {markers: [RTH1, RTH2, RTH3], calibration_marker: RKNM}}
  ankle_medial_left:  {cluster: {markers: [LFT1, LFT2, LFT3], calibration_marker: LANM}}
  ankle_medial_right: {cluster: {markers: [RFT1, RFT2, RFT3], calibration_marker: RANM}}
  knee_left:      {midpoint: [LKNE, knee_medial_left]}
  knee_right:     {midpoint: [RKNE, knee_medial_right]}
  ankle_left:     {midpoint: [LANK, ankle_medial_left]}
  ankle_right:    {midpoint: [RANK, ankle_medial_right]}
trochanters: [LGTR, RGTR]
xiphoid: XIPH
# lateral BoS edges for the adjusted lateral MoS (c̄ = (c − b_R)/|b_R − b_L|)
lateral_boundary: {right: RMT5, left: LMT5}
bos:
  left: [LHEE, LMT5, LTOE]
  right: [RHEE, RMT5, RTOE]
platform: [PLT1, PLT2, PLT3, PLT4]
