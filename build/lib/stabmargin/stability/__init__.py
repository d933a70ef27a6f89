"""Stability measures on kinematic arrays: extrapolated CoM, base of support, margin of stability,
error metrics, and the perturbation events (onset, MoS extreme, P1/P2, stepping strategy)."""
