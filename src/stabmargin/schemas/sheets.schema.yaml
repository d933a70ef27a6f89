$schema: "https://json-schema.org/draft/2020-12/schema"
title: stabmargin participant and trial sheets
description: >-
  One row of each sheet (TSV, one header line), validated row by row by stabmargin.io.sheets.
  A cell is read by the type its column declares: `number` columns as a finite number (else the
  text stays, and fails the type), `boolean` columns from true/yes/1 or false/no/0 (any case,
  spaces around ignored); every other cell as text. An empty cell of a column that is not
  `required` is absent. `required` lists the columns the header must have; other columns are
  allowed and ignored. `x-message` (a str.format template of the subschema's keywords and
  `column`, `value` (the cell as written) and `number` (the cell as read)) words the problem when
  a rule of its subschema fails; per cell only the first failing rule is reported, in the order
  written here. What a row alone cannot tell stays in the code: an unknown participant, a
  duplicate id, a file outside `dataset.root` or missing, one file under two trials.
$defs:
  id:
    description: >-
      A participant or trial id. Ids name folders and files of the outputs: letters, digits,
      "_", "-" and "." (not leading, never ".."), at most 64 characters, so that no id can point
      outside its output folder.
    type: string
    allOf:
      - minLength: 1
        x-message: "empty {column} id"
      - not: {pattern: "^\\s|\\s$"}
        x-message: "{column} id {value!r} has leading or trailing spaces"
      - pattern: "^(?!.*\\.\\.)[A-Za-z0-9][A-Za-z0-9_.-]{0,63}$"
        x-message: >-
          {column} id {value!r} may hold only letters, digits, '_', '-' and single '.', start
          with a letter or digit and have at most 64 characters (it names output folders)
  participant:
    description: One row of the participant sheet.
    type: object
    required: [participant, sex, age_y, height_m, mass_kg]
    properties:
      participant: {$ref: "#/$defs/id"}
      sex:
        description: F or M; empty if unknown.
        enum: ["F", "M", ""]
        x-message: "sex '{value}' is not F or M"
      age_y:
        description: Age (years); informative, not used by the analysis and not checked.
        type: string
      # Plausible adult ranges (SI): a value outside is almost always a unit error (cm for m, g for
      # kg), hence a positive number first, then the range.
      height_m:
        description: >-
          Standing height (m). An empty cell is filled from the C3D PROCESSING group
          (``Height``) of the participant's trials where it has one (the QC table says which).
        type: number
        x-may-be-empty: true
        exclusiveMinimum: 0
        x-message: &positive "{column} '{value}' is not a positive number"
        allOf:
          - {minimum: 0.5, maximum: 2.5,
             x-message: &plausible "{column} {number:g} is outside the plausible range [{minimum:g}, {maximum:g}] (unit?)"}
      mass_kg:
        description: >-
          Body mass (kg). An empty cell is filled from the C3D PROCESSING group (``Bodymass``)
          of the participant's trials where it has one (the QC table says which).
        type: number
        x-may-be-empty: true
        exclusiveMinimum: 0
        x-message: *positive
        allOf:
          - {minimum: 10.0, maximum: 300.0, x-message: *plausible}
      trochanteric_height_m:
        description: >-
          Optional trochanteric height (m); empty: measured from the trochanter landmarks in the
          quiet or static trial.
        type: number
        exclusiveMinimum: 0
        x-message: *positive
        allOf:
          - {minimum: 0.3, maximum: 1.5, x-message: *plausible}
      # Subject measurements (issue 18/19): optional; an empty cell is filled from the C3D PROCESSING
      # group of the participant's trials (stabmargin.io.processing), the sheet winning.
      leg_length_m:
        description: >-
          Leg length (m) for Hof's pendulum: where given, omega0 = sqrt(g / leg_length_m) on both axes instead of sqrt(g / (stability.leg_factor_* x trochanteric height)). Not filled from the C3D file.
        type: number
        exclusiveMinimum: 0
        x-message: *positive
        allOf:
          - {minimum: 0.3, maximum: 1.5, x-message: *plausible}
      leg_length_left_m:
        description: >-
          Left leg length, ASIS to medial malleolus (m), for the Plug-in Gait hip centre (Davis 1991); empty - C3D PROCESSING LLegLength.
        type: number
        exclusiveMinimum: 0
        x-message: *positive
        allOf:
          - {minimum: 0.3, maximum: 1.5, x-message: *plausible}
      leg_length_right_m:
        description: >-
          Right leg length (m), as leg_length_left_m; empty - PROCESSING RLegLength.
        type: number
        exclusiveMinimum: 0
        x-message: *positive
        allOf:
          - {minimum: 0.3, maximum: 1.5, x-message: *plausible}
      knee_width_left_m:
        description: >-
          Left knee width (m), Plug-in Gait knee centre; empty - PROCESSING LKneeWidth.
        type: number
        exclusiveMinimum: 0
        x-message: *positive
        allOf:
          - {minimum: 0.03, maximum: 0.25, x-message: *plausible}
      knee_width_right_m:
        description: >-
          Right knee width (m); empty - PROCESSING RKneeWidth.
        type: number
        exclusiveMinimum: 0
        x-message: *positive
        allOf:
          - {minimum: 0.03, maximum: 0.25, x-message: *plausible}
      ankle_width_left_m:
        description: >-
          Left ankle width (m), Plug-in Gait ankle centre; empty - PROCESSING LAnkleWidth.
        type: number
        exclusiveMinimum: 0
        x-message: *positive
        allOf:
          - {minimum: 0.02, maximum: 0.2, x-message: *plausible}
      ankle_width_right_m:
        description: >-
          Right ankle width (m); empty - PROCESSING RAnkleWidth.
        type: number
        exclusiveMinimum: 0
        x-message: *positive
        allOf:
          - {minimum: 0.02, maximum: 0.2, x-message: *plausible}
      marker_diameter_m:
        description: >-
          Marker diameter (m), for the Plug-in Gait joint centres; empty - PROCESSING MarkerDiameter.
        type: number
        exclusiveMinimum: 0
        x-message: *positive
        allOf:
          - {minimum: 0.003, maximum: 0.04, x-message: *plausible}
      inter_asis_distance_m:
        description: >-
          Inter-ASIS distance (m), Plug-in Gait hip centre; empty - PROCESSING InterAsisDistance, else measured from LASI-RASI in each trial.
        type: number
        exclusiveMinimum: 0
        x-message: *positive
        allOf:
          - {minimum: 0.1, maximum: 0.5, x-message: *plausible}
      asis_trochanter_distance_left_m:
        description: >-
          Left ASIS-trochanter distance (m); empty - PROCESSING, else Davis' 0.1288 x leg length - 0.04856 m.
        type: number
        exclusiveMinimum: 0
        x-message: *positive
        allOf:
          - {minimum: 0.0, maximum: 0.25, x-message: *plausible}
      asis_trochanter_distance_right_m:
        description: >-
          Right ASIS-trochanter distance (m), as the left.
        type: number
        exclusiveMinimum: 0
        x-message: *positive
        allOf:
          - {minimum: 0.0, maximum: 0.25, x-message: *plausible}
      shoulder_offset_left_m:
        description: >-
          Left shoulder offset (m), Plug-in Gait shoulder centre; empty - PROCESSING LShoulderOffset.
        type: number
        exclusiveMinimum: 0
        x-message: *positive
        allOf:
          - {minimum: 0.0, maximum: 0.2, x-message: *plausible}
      shoulder_offset_right_m:
        description: >-
          Right shoulder offset (m); empty - PROCESSING RShoulderOffset.
        type: number
        exclusiveMinimum: 0
        x-message: *positive
        allOf:
          - {minimum: 0.0, maximum: 0.2, x-message: *plausible}
      elbow_width_left_m:
        description: >-
          Left elbow width (m), Plug-in Gait elbow centre; empty - PROCESSING LElbowWidth.
        type: number
        exclusiveMinimum: 0
        x-message: *positive
        allOf:
          - {minimum: 0.02, maximum: 0.2, x-message: *plausible}
      elbow_width_right_m:
        description: >-
          Right elbow width (m); empty - PROCESSING RElbowWidth.
        type: number
        exclusiveMinimum: 0
        x-message: *positive
        allOf:
          - {minimum: 0.02, maximum: 0.2, x-message: *plausible}
      wrist_width_left_m:
        description: >-
          Left wrist width (m), Plug-in Gait wrist centre; empty - PROCESSING LWristWidth.
        type: number
        exclusiveMinimum: 0
        x-message: *positive
        allOf:
          - {minimum: 0.01, maximum: 0.15, x-message: *plausible}
      wrist_width_right_m:
        description: >-
          Right wrist width (m); empty - PROCESSING RWristWidth.
        type: number
        exclusiveMinimum: 0
        x-message: *positive
        allOf:
          - {minimum: 0.01, maximum: 0.15, x-message: *plausible}
      hand_thickness_left_m:
        description: >-
          Left hand thickness (m), Plug-in Gait hand; empty - PROCESSING LHandThickness.
        type: number
        exclusiveMinimum: 0
        x-message: *positive
        allOf:
          - {minimum: 0.005, maximum: 0.1, x-message: *plausible}
      hand_thickness_right_m:
        description: >-
          Right hand thickness (m); empty - PROCESSING RHandThickness.
        type: number
        exclusiveMinimum: 0
        x-message: *positive
        allOf:
          - {minimum: 0.005, maximum: 0.1, x-message: *plausible}
      notes: {description: Free text., type: string}
  trial:
    description: One row of the trial sheet.
    type: object
    required: [participant, trial, file, condition, direction, magnitude, include]
    properties:
      participant:
        description: A participant of the participant sheet (checked by the code, across sheets).
        type: string
      trial: {$ref: "#/$defs/id"}
      file:
        description: >-
          C3D file, relative to dataset.root (or absolute); must resolve, links followed, to an
          existing file inside dataset.root (checked by the code).
        type: string
      condition:
        enum: [gait, perturbation, quiet, static]
        x-message: "condition '{value}' not in {enum}"
      direction: {description: "Perturbation direction; free for other conditions.", type: string}
      magnitude: {description: "Perturbation magnitude; free for other conditions.", type: string}
      include:
        description: Whether the trial is analysed.
        type: boolean
        x-message: "include '{value}' is not true or false"
      reason: {description: Why a trial is left out (free text)., type: string}
      # Events from the lab (issue 18): C3D frame numbers as in the file. The onset replaces the
      # detection from the platform (a platform without markers needs it); the end frame ends
      # the analysis window earlier than the configured duration.
      onset_frame:
        description: Optional perturbation onset, C3D frame number; empty - detected from the platform.
        type: number
        minimum: 1
        multipleOf: 1
        x-message: "{column} '{value}' is not a frame number (a positive integer)"
      end_frame:
        description: Optional last frame of the analysis window, C3D frame number; empty - onset + stability.window_s.
        type: number
        minimum: 1
        multipleOf: 1
        x-message: "{column} '{value}' is not a frame number (a positive integer)"
    if:
      properties: {condition: {const: perturbation}}
    then:
      properties:
        direction:
          enum: [backward, forward, left, right]
          x-message: "direction '{value}' not in {enum}"
        magnitude:
          enum: [large, small]
          x-message: "magnitude '{value}' not in {enum}"
