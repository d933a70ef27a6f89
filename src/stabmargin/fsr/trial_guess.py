"""Initial guess from a counterbalance trial, as the thesis did: the participant's frontal-plane
posture mapped onto the six-body model's coordinates and resampled to the collocation mesh.

Model coordinates (``model.UPRIGHT`` = standing upright): ``q = (p_x, phi1, phi2, phi3, phi4)``
with ``x`` leftward and angles measured from ``+x`` towards up: ``phi1`` right ankle -> right hip,
``phi2`` right hip -> left hip, ``phi3`` left hip -> left ankle, ``phi4`` left ankle -> sole (at
right angles to the line from the left medial malleolus to the left ankle joint centre). ``p_x``
is the platform's lateral displacement from the window's first frame.
"""
from __future__ import annotations

import numpy as np

from .collocation import CollocationOCP
from .guesses import posture_path_guess, resample_to_mesh

COLUMNS = ["time_s", "p_x_m", "phi1_rad", "phi2_rad", "phi3_rad", "phi4_rad"]


def _angle(a: np.ndarray, b: np.ndarray, left: np.ndarray, up: np.ndarray) -> np.ndarray:
    d = b - a
    return np.arctan2(d @ up, d @ left)


def model_coordinates(hip_right, hip_left, ankle_right, ankle_left, ankle_left_medial, platform,
                      vertical_axis: int = 2) -> np.ndarray:
    """Frontal-plane model coordinates of a trial, (n, 5).

    Parameters
    ----------
    hip_right, hip_left, ankle_right, ankle_left : (n, 3) joint centres, m.
    ankle_left_medial : (n, 3) the left medial malleolus, m (the foot's lateral-medial line runs
        from it through the ankle joint centre).
    platform : (n, 3) platform position, m.
    vertical_axis : index of the lab's vertical axis.

    The lab's lateral direction is taken as the horizontal direction from the right to the left
    hip joint centre, averaged over the trial, so either lab handedness works.
    """
    up = np.zeros(3)
    up[vertical_axis] = 1.0
    across = np.nanmean(np.asarray(hip_left) - np.asarray(hip_right), axis=0)
    across[vertical_axis] = 0.0
    if not np.isfinite(across).all() or np.linalg.norm(across) < 1e-6:
        raise ValueError("cannot find the lateral direction: "
                         "hip joint centres missing or coincident")
    left = across / np.linalg.norm(across)
    phi1 = _angle(ankle_right, hip_right, left, up)
    phi2 = _angle(hip_right, hip_left, left, up)
    phi3 = _angle(hip_left, ankle_left, left, up)
    phi4 = _angle(ankle_left_medial, ankle_left, left, up) - np.pi / 2
    p_x = (np.asarray(platform) - np.asarray(platform)[0]) @ left
    q = np.column_stack([p_x, phi1, phi2, phi3, phi4])
    q[:, 1:] = np.unwrap(q[:, 1:], axis=0)
    return q


def trial_guess(ocp: CollocationOCP, t_s: np.ndarray, q: np.ndarray, q_ref: np.ndarray,
                tf: float = 1.0, tds: float = 0.02, act: float = 0.1) -> np.ndarray:
    """Decision vector: the trial's posture resampled to the mesh over [0, tf], shifted so it
    starts at ``q_ref`` (the shift fades out linearly), platform from the condition."""
    tds = tds if ocp.has_ds else 0.0
    t = ocp.node_times(tds, tf)
    Q = resample_to_mesh(np.asarray(t_s, float), np.asarray(q, float), t).T
    Q += (np.asarray(q_ref) - Q[:, 0])[:, None] * np.linspace(1.0, 0.0, len(t))[None]
    return posture_path_guess(ocp, t, Q, np.full((8, len(t)), act), tds, tf)
