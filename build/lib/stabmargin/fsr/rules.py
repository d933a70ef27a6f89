"""The FSR's modelling rules, importable without CasADi (the lateral analysis, the report and
the workflow read them)."""
import numpy as np

# What the left foot may do at t0 when a point starting in double support releases it at once:
#   free         q(t0) = q_ref only, velocities free (the thesis' initial condition); the planted
#                foot may start sliding or rolling at any speed;
#   lift_only    the foot may only leave the platform upward: no horizontal sole velocity
#                relative to the platform, neither sole edge moving down (no roll into the floor);
#   foot_at_rest J(q) qdot = 0: the foot starts at rest on the platform (sole, edges, roll).
START_STATES = ("free", "lift_only", "foot_at_rest")
# How the motion must end (in single stance on the stance foot, CoM inside it by com_margin_m):
#   thesis       CoM velocity and acceleration equal to the platform's at tf (one instant);
#   static_hold  a posture that can be held: every joint at rest (rates and accelerations zero)
#                and the activations steady (u = a), so gravity is balanced by the springs and
#                the activations within the torque limits, with the right-foot CoP constraints.
TERMINALS = ("thesis", "static_hold")


OMEGA0_RULES = ("stated", "leg_factor", "com_height")


def omega0_per_s(cfg: dict) -> float:
    """ω0 (1/s) that turns the FSR's CoM velocities into extrapolated velocities ċ/ω0, by
    ``body.omega0_rule``: ``stated`` (``body.omega0_per_s``, Table 6.1: 2.74), ``leg_factor``
    (sqrt(g/ℓ) with ℓ = ``body.omega0_leg_factor`` × the model's greater-trochanter height, the
    rule the lateral analysis applies to each participant: 2.77 for 1.80 m) or ``com_height``
    (sqrt(g/c_z), the inverted pendulum of the model's CoM height: 3.12). The two derived rules
    follow ``fsr.overrides`` of the body; ``stated`` does not.
    """
    b = cfg["body"]
    rule = b.get("omega0_rule", "stated")
    if rule == "stated":
        return float(b["omega0_per_s"])
    if rule == "leg_factor":
        trochanter_m = cfg["winter"]["greater_trochanter_height_frac"] * b["height_m"]
        return float(np.sqrt(b["gravity_m_s2"] / (b["omega0_leg_factor"] * trochanter_m)))
    if rule == "com_height":
        return float(np.sqrt(b["gravity_m_s2"] / b["com_height_m"]))
    raise ValueError(f"body.omega0_rule {rule!r}: expected one of {OMEGA0_RULES}")


__all__ = ["OMEGA0_RULES", "START_STATES", "TERMINALS", "omega0_per_s"]
