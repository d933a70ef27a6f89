"""Names of the FSR's modelling rules, importable without CasADi (the lateral analysis and the
workflow read them)."""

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


__all__ = ["START_STATES", "TERMINALS"]
