"""Subject-specific FSR (beyond the thesis, which solved one generic 1.80 m / 75 kg body): the
six-body model scaled to a participant.

Scaling rules (each a dotted-path override of the model file, so that the scaled model is the
generic one wherever the participant matches it):

- ``body.height_m``, ``body.mass_kg``: the participant's (sheet). Every length that the model
  derives from Winter's height fractions (knee, ankle, foot width) scales with height; every
  segment mass, peak torque (N·m/kg) and the joint stiffnesses (fractions of m g c_z) with mass.
- ``winter.greater_trochanter_height_frac``: the participant's trochanteric height (sheet or
  static trial, as the pipeline used it) over the height: the legs' length.
- ``winter.pelvis_width_frac``: the generic model stands with its ankles under its hips, so its
  BoS width ℓ_B is the hip width plus one foot width; the participant's ℓ_B (the lateral BoS
  edges' distance in the stance they were perturbed from) sets the hip width:
  (ℓ_B − foot width) / height. A stance narrower than one foot width plus 5 cm is an error.
- ``body.com_height_m``: the generic c_z (Table 6.1) times height / generic height (geometric
  scaling; it sets the HAT's CoM height and the stiffnesses as in the generic model).
- ``body.omega0_per_s``: the participant's own ω0 (the lateral analysis's rule), so that the
  participant's boundaries ċ/ω0 and their ξ use one ω0 (the rule ``stated`` then keeps it).
"""
from __future__ import annotations

import copy

from .parameters import apply_overrides

#: narrowest hip width the scaled model may get, m: below it the legs would overlap
MIN_HIP_WIDTH_M = 0.05
BODY_COLUMNS = ("height_m", "mass_kg", "trochanteric_height_m", "bos_width_m", "omega0_per_s")


def subject_overrides(cfg: dict, body: dict, who: str = "participant") -> dict:
    """The model-file overrides that scale the generic model ``cfg`` to ``body`` (keys of
    ``BODY_COLUMNS``: height m, mass kg, trochanteric height m, BoS width m, ω0 1/s)."""
    missing = [k for k in BODY_COLUMNS if body.get(k) is None or body[k] != body[k]]
    if missing:
        raise ValueError(f"subject-specific FSR of {who}: no {', '.join(missing)}")
    h, generic_h = float(body["height_m"]), float(cfg["body"]["height_m"])
    foot_m = cfg["winter"]["foot_width_frac"] * h
    hip_m = float(body["bos_width_m"]) - foot_m
    if hip_m < MIN_HIP_WIDTH_M:
        raise ValueError(f"subject-specific FSR of {who}: BoS width {body['bos_width_m']:.3f} m "
                         f"leaves a hip width of {hip_m:.3f} m after one foot ({foot_m:.3f} m); "
                         f"the model needs at least {MIN_HIP_WIDTH_M} m")
    return {"body.height_m": h, "body.mass_kg": float(body["mass_kg"]),
            "winter.greater_trochanter_height_frac": float(body["trochanteric_height_m"]) / h,
            "winter.pelvis_width_frac": hip_m / h,
            "body.com_height_m": cfg["body"]["com_height_m"] * h / generic_h,
            "body.omega0_per_s": float(body["omega0_per_s"])}


def scaled_model(cfg: dict, body: dict, who: str = "participant") -> dict:
    """A copy of the model file ``cfg`` scaled to ``body`` (:func:`subject_overrides`)."""
    out = apply_overrides(copy.deepcopy(cfg), subject_overrides(cfg, body, who),
                          f"the model scaled to {who}")
    out["body"]["omega0_rule"] = "stated"
    out.setdefault("subject", {})["participant"] = who
    return out


def generic_body(cfg: dict) -> dict:
    """The generic model's own body in ``BODY_COLUMNS`` terms (scaling to it is the identity)."""
    from .parameters import params_from_dict
    from .rules import omega0_per_s
    p = params_from_dict(cfg)
    return {"height_m": cfg["body"]["height_m"], "mass_kg": cfg["body"]["mass_kg"],
            "trochanteric_height_m": cfg["winter"]["greater_trochanter_height_frac"]
            * cfg["body"]["height_m"], "bos_width_m": p.bos_width_m,
            "omega0_per_s": omega0_per_s(cfg)}
