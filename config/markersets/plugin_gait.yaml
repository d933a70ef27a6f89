# Vicon Plug-in Gait full-body marker set. Hip joint centres by the Harrington et al. (2007)
# regression from ASIS/PSIS; knee and ankle centres by Plug-in Gait's chord function where the
# subject's widths are known, else the lateral markers moved medially by half a typical joint
# width; shoulder centres are the acromion markers moved toward the elbow; wrist
# centres the midpoint of the wrist bar (the Winter variants' landmarks). The `pig_*` landmarks are
# Plug-in Gait's own joint centres from the subject's measurements (segment_models/plugin_gait.yaml).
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
  # knee and ankle centres: Plug-in Gait's chord function where the subject's knee/ankle widths
  # (and marker diameter) are known (sheet or C3D PROCESSING), else the lateral marker moved
  # medially by half a typical joint width
  knee_left:
    alternatives:
      - {plugin_gait: knee_left}
      - {offset: {from: LKNE, toward: RKNE, distance_m: 0.05}}
  knee_right:
    alternatives:
      - {plugin_gait: knee_right}
      - {offset: {from: RKNE, toward: LKNE, distance_m: 0.05}}
  ankle_left:
    alternatives:
      - {plugin_gait: ankle_left}
      - {offset: {from: LANK, toward: RANK, distance_m: 0.035}}
  ankle_right:
    alternatives:
      - {plugin_gait: ankle_right}
      - {offset: {from: RANK, toward: LANK, distance_m: 0.035}}
  # Vicon Plug-in Gait's own points (kinematics/plugin_gait.py; they need the subject's
  # measurements: participant sheet or the C3D PROCESSING group), for segment_models/plugin_gait.yaml
  pig_pelvis_origin:   {plugin_gait: pelvis_origin}
  pig_hip_left:        {plugin_gait: hip_left}
  pig_hip_right:       {plugin_gait: hip_right}
  pig_hip_mid:         {plugin_gait: hip_mid}
  pig_l5:              {plugin_gait: l5}
  pig_knee_left:       {plugin_gait: knee_left}
  pig_knee_right:      {plugin_gait: knee_right}
  pig_ankle_left:      {plugin_gait: ankle_left}
  pig_ankle_right:     {plugin_gait: ankle_right}
  pig_shoulder_left:   {plugin_gait: shoulder_left}
  pig_shoulder_right:  {plugin_gait: shoulder_right}
  pig_elbow_left:      {plugin_gait: elbow_left}
  pig_elbow_right:     {plugin_gait: elbow_right}
  pig_wrist_left:      {plugin_gait: wrist_left}
  pig_wrist_right:     {plugin_gait: wrist_right}
  pig_hand_end_left:   {plugin_gait: hand_end_left}
  pig_hand_end_right:  {plugin_gait: hand_end_right}
  pig_c7:              {plugin_gait: c7}
  pig_thorax_origin:   {plugin_gait: thorax_origin}
  pig_thorax_com:      {plugin_gait: thorax_com}
  pig_head_centre:     {plugin_gait: head_centre}
  pig_head_front:      {plugin_gait: head_front}
trochanters: [hip_left, hip_right]   # no trochanter markers in Plug-in Gait: hip centres stand in
xiphoid: STRN
# lateral BoS edges for the adjusted lateral MoS (c̄ = (c − b_R)/|b_R − b_L|)
lateral_boundary: {right: RMT5, left: LMT5}
bos:
  left: [LHEE, LMT5, LTOE, LANK]
  right: [RHEE, RMT5, RTOE, RANK]
platform: []
