"""3-D 13-segment skeleton and marker placement from the planar model states.

The sagittal model gives the leg and head-arms-trunk pitch angles, the frontal model the
absolute angles of the right leg, pelvis (right-to-left hip line), trunk and left leg; the
arm model the arm angles. Points are built in the platform frame (x forward, y left, z up,
origin on the platform surface midway between the ankles) and translated with the platform.

Markers sit on the skeleton such that the landmark definitions of ``config/markersets/
thesis.yaml`` return the skeleton's joint centres from noise-free markers: the ear, C7/CLAV,
T10/XIPH, elbow and wrist pairs are symmetric about their landmark, knee and ankle marker pairs
straddle the joint centre along the segment's medio-lateral axis; the ASIS/PSIS are placed by
inverting the Harrington regression and displacing the result by the participant's regression
error (``Body.hjc_error_m``), so the pipeline's hip joint centres are off by that error.
Extra landmarks (vertex, omphalion, hand, heel, toe) are de Leva's segment endpoints
(``anthropometry``).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .anthropometry import HAND_LENGTH, OMPHALION_ABOVE_HIPS
from .body import Body

MOTION_MARKERS = ("LEAR REAR C7 CLAV T10 XIPH LSHO RSHO LELB LELM RELB RELM LWRA LWRB RWRA RWRB "
                  "LASI RASI LPSI RPSI LGTR RGTR LTH1 LTH2 LTH3 RTH1 RTH2 RTH3 LKNE RKNE LANK RANK "
                  "LFT1 LFT2 LFT3 RFT1 RFT2 RFT3 LHEE LMT5 LTOE RHEE RMT5 RTOE "
                  "PLT1 PLT2 PLT3 PLT4").split()
STATIC_ONLY_MARKERS = ["LKNM", "RKNM", "LANM", "RANM"]
PLATFORM_MARKERS = ["PLT1", "PLT2", "PLT3", "PLT4"]
CLUSTER_MARKERS = ["LTH1", "LTH2", "LTH3", "RTH1", "RTH2", "RTH3",
                   "LFT1", "LFT2", "LFT3", "RFT1", "RFT2", "RFT3"]
REST_ABDUCTION_RAD = 0.05
PLATFORM_LOCAL_M = np.array([[0.45, 0.55, 0.005], [0.45, -0.55, 0.005],
                             [-0.45, -0.55, 0.005], [-0.45, 0.55, 0.005]])


@dataclass
class Pose:
    """Per-frame state of the skeleton (arrays of shape (n,), radians, or (n, 3) metres).

    ``left_ankle_m`` is the left ankle joint centre in the platform frame (the generator
    decides whether the foot is on the ground, pinned, or swinging); the right foot never
    leaves the platform.
    """

    theta_leg: np.ndarray
    theta_hat: np.ndarray
    phi_rleg: np.ndarray
    phi_pelvis: np.ndarray
    phi_trunk: np.ndarray
    left_ankle_m: np.ndarray
    arm_flex: dict           # side -> (n,) shoulder flexion (rad, forward positive)
    arm_abd: dict            # side -> (n,) shoulder abduction (rad, outward positive)
    elbow_flex: dict         # side -> (n,) elbow flexion (rad)


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def _rot_y(v: np.ndarray, theta: np.ndarray) -> np.ndarray:
    c, s = np.cos(theta), np.sin(theta)
    return np.stack([v[..., 0] * c + v[..., 2] * s, v[..., 1], -v[..., 0] * s + v[..., 2] * c], -1)


def frame_from(primary: np.ndarray, hint: np.ndarray, primary_axis: str) -> np.ndarray:
    """Rotation matrices (n, 3, 3), columns = local x, y, z in lab coordinates.

    ``primary`` is the exact direction of local ``primary_axis`` ('y' or 'z'); ``hint`` (the
    approximate local x) is orthogonalised against it.
    """
    p = _unit(primary)
    x = _unit(hint - np.sum(hint * p, -1, keepdims=True) * p)
    if primary_axis == "z":
        return np.stack([x, np.cross(p, x), p], axis=-1)
    return np.stack([x, p, np.cross(x, p)], axis=-1)


def _place(origin: np.ndarray, rot: np.ndarray, local) -> np.ndarray:
    return origin + np.einsum("nij,j->ni", rot, np.asarray(local, float))


def knee_by_ik(hip: np.ndarray, ankle: np.ndarray, thigh_m: float, shank_m: float) -> np.ndarray:
    """Knee joint centre (n, 3) of a two-link leg, flexing forward (+x); straight when the
    hip-ankle distance reaches the leg length (the leg then stretches proportionally)."""
    d_vec = hip - ankle
    d = np.linalg.norm(d_vec, axis=-1, keepdims=True)
    e = d_vec / d
    along = np.clip((shank_m ** 2 - thigh_m ** 2 + d ** 2) / (2 * d), 0, shank_m)
    perp = np.sqrt(np.clip(shank_m ** 2 - along ** 2, 0, None))
    straight = d >= thigh_m + shank_m
    along = np.where(straight, d * shank_m / (thigh_m + shank_m), along)
    fwd = np.array([1.0, 0.0, 0.0]) - e[:, :1] * e
    return ankle + along * e + np.where(straight, 0.0, perp) * _unit(fwd)


def _hat_frames(body: Body, pose: Pose, right_ankle: np.ndarray):
    """Hip centres, pelvis and trunk frames, lumbar joint (all in the platform frame)."""
    length, width = body.leg_length_m, body.hip_width_m
    zero = np.zeros_like(pose.phi_rleg)
    rh_rel = np.stack([zero, length * np.sin(pose.phi_rleg), length * np.cos(pose.phi_rleg)], -1)
    pel = np.stack([zero, width * np.sin(pose.phi_pelvis), width * np.cos(pose.phi_pelvis)], -1)
    hip_r = right_ankle + _rot_y(rh_rel, pose.theta_leg)
    hip_l = right_ankle + _rot_y(rh_rel + pel, pose.theta_leg)
    fwd = _rot_y(np.tile([1.0, 0.0, 0.0], (zero.size, 1)), pose.theta_hat)
    r_pelvis = frame_from(hip_l - hip_r, fwd, "y")
    hip_mid = 0.5 * (hip_l + hip_r)
    # the lumbar joint is anatomical: midway between ASIS and PSIS level of an error-free
    # Harrington pelvis, whatever the participant's regression error does to the markers
    ax, _, az = Body(body.height_m, body.mass_kg, body.stance_width_m).asis_offset_m()
    pc_local = np.array([ax - 0.5 * body.length("asis_psis_depth"), 0.0, az])
    lumbar = _place(hip_mid, r_pelvis, pc_local)
    up = _rot_y(np.stack([zero, np.sin(pose.phi_trunk), np.cos(pose.phi_trunk)], -1), pose.theta_hat)
    r_trunk = frame_from(up, fwd, "z")
    return hip_l, hip_r, hip_mid, r_pelvis, lumbar, r_trunk, pc_local


def _arm(side: str, sign: float, shoulder, r_trunk, body: Body, pose: Pose, pts, lms):
    flex, abd, elb = pose.arm_flex[side], pose.arm_abd[side], pose.elbow_flex[side]
    local = np.stack([np.sin(flex) * np.cos(abd), sign * np.sin(abd), -np.cos(flex) * np.cos(abd)], -1)
    d_ua = np.einsum("nij,nj->ni", r_trunk, local)
    elbow = shoulder + body.length("upper_arm") * d_ua
    axis = _unit(r_trunk[:, :, 1] - np.sum(r_trunk[:, :, 1] * d_ua, -1, keepdims=True) * d_ua)
    fore = np.cross(d_ua, axis)
    d_fa = np.cos(elb)[:, None] * d_ua + np.sin(elb)[:, None] * fore
    wrist = elbow + body.length("forearm") * d_fa
    s = side[0].upper()
    we, ww = 0.5 * body.length("elbow_width"), 0.5 * body.length("wrist_width")
    pts[f"{s}ELB"], pts[f"{s}ELM"] = elbow + sign * we * axis, elbow - sign * we * axis
    radial = np.cross(d_fa, axis)
    pts[f"{s}WRA"], pts[f"{s}WRB"] = wrist + ww * radial, wrist - ww * radial
    lms[f"elbow_{side}"], lms[f"wrist_{side}"] = elbow, wrist
    lms[f"hand_{side}"] = wrist + HAND_LENGTH * body.height_m * d_fa


def _leg(side: str, sign: float, hip, ankle, body: Body, pts, lms, static: bool):
    knee = knee_by_ik(hip, ankle, body.thigh_m, body.shank_m)
    fwd = np.tile([1.0, 0.0, 0.0], (hip.shape[0], 1))
    r_thigh, r_shank = frame_from(hip - knee, fwd, "z"), frame_from(knee - ankle, fwd, "z")
    s, lt = side[0].upper(), body.thigh_m
    kw, aw, lat = 0.5 * body.length("knee_width"), 0.5 * body.length("ankle_width"), sign
    pts[f"{s}GTR"] = _place(hip, r_thigh, [0.0, lat * body.length("trochanter_offset"), 0.0])
    plate = kw + 0.035
    for i, (x, zf) in enumerate([(0.035, -0.40), (-0.035, -0.46), (0.005, -0.62)], start=1):
        pts[f"{s}TH{i}"] = _place(hip, r_thigh, [x, lat * plate, zf * lt])
    pts[f"{s}KNE"] = _place(knee, r_thigh, [0.0, lat * kw, 0.0])
    pts[f"{s}ANK"] = _place(ankle, r_shank, [0.0, lat * aw, 0.0])
    if static:
        pts[f"{s}KNM"] = _place(knee, r_thigh, [0.0, -lat * kw, 0.0])
        pts[f"{s}ANM"] = _place(ankle, r_shank, [0.0, -lat * aw, 0.0])
    fl, fw, ha = body.length("foot_length"), body.length("foot_width"), body.length("ankle_height")
    foot = {"HEE": [-0.21 * fl, 0.0, 0.03 - ha], "MT5": [0.41 * fl, lat * 0.5 * fw, 0.015 - ha],
            "TOE": [0.77 * fl, -lat * 0.004, 0.02 - ha],
            "FT1": [0.10 * fl, lat * 0.012, 0.062 - ha], "FT2": [0.30 * fl, -lat * 0.012, 0.052 - ha],
            "FT3": [0.24 * fl, lat * 0.030, 0.046 - ha]}
    for key, local in foot.items():
        pts[f"{s}{key}"] = ankle + np.asarray(local)
    # de Leva's foot axis (heel to toe tip), at half the ankle height so its CoM is in the foot
    lms[f"heel_{side}"] = ankle + np.array([-0.21 * fl, 0.0, -0.5 * ha])
    lms[f"toe_{side}"] = ankle + np.array([0.77 * fl, 0.0, -0.5 * ha])
    lms[f"hip_{side}"], lms[f"knee_{side}"], lms[f"ankle_{side}"] = hip, knee, ankle


def compose(body: Body, pose: Pose, platform_xy_m: np.ndarray, static: bool = False
            ) -> tuple[dict[str, np.ndarray], dict[str, np.ndarray]]:
    """Landmarks and markers (each name -> (n, 3) metres, lab frame) of a pose sequence.

    Parameters
    ----------
    body : participant geometry.
    pose : per-frame model state.
    platform_xy_m : (n, 2) platform displacement in the lab.
    static : also place the medial knee and ankle markers (static trial).
    """
    n = pose.theta_leg.size
    ha, s = body.length("ankle_height"), body.stance_width_m
    right_ankle = np.tile([0.0, -0.5 * s, ha], (n, 1))
    hip_l, hip_r, hip_mid, r_pel, lumbar, r_trunk, pc_local = _hat_frames(body, pose, right_ankle)
    pts, lms = {}, {"hip_mid": hip_mid, "pelvis_centre": lumbar}
    ax, ay, az = body.asis_offset_m()
    pw, pd, pp = body.length("inter_asis"), body.length("asis_psis_depth"), body.length("psis_half_width")
    for lab, local in {"LASI": [ax, ay + pw / 2, az], "RASI": [ax, ay - pw / 2, az],
                       "LPSI": [ax - pd, ay + pp, az], "RPSI": [ax - pd, ay - pp, az]}.items():
        pts[lab] = _place(hip_mid, r_pel, local)
    z0 = body.length("hip_height") + pc_local[2]
    dx = -pc_local[0]
    tl = [dx, 0.0, body.length("thorax_low_height") - z0]
    nk = [dx, 0.0, body.length("neck_height") - z0]
    hd = [dx + 0.01, 0.0, body.length("head_centre_height") - z0]
    cd, nd, hw = body.length("chest_depth") / 2, body.length("neck_depth") / 2, body.length("head_half_width")
    lms["thorax_low"], lms["neck"], lms["head_centre"] = (_place(lumbar, r_trunk, p) for p in (tl, nk, hd))
    # de Leva's extra endpoints (anthropometry.LINKS): vertex and omphalion on the trunk, the
    # omphalion's neutral position also as a point of the pelvis (the lower trunk moves with it)
    omph_z = body.length("hip_height") + OMPHALION_ABOVE_HIPS * body.height_m
    lms["vertex"] = _place(lumbar, r_trunk, [dx, 0.0, body.height_m - z0])
    lms["omphalion"] = _place(lumbar, r_trunk, [dx, 0.0, omph_z - z0])
    lms["omphalion_pelvis"] = _place(hip_mid, r_pel, [0.0, 0.0, omph_z - body.length("hip_height")])
    offsets = {"T10": (tl, [-cd, 0, 0.01]), "XIPH": (tl, [cd, 0, -0.01]),
               "C7": (nk, [-nd, 0, 0.015]), "CLAV": (nk, [nd, 0, -0.015]),
               "LEAR": (hd, [0, hw, 0]), "REAR": (hd, [0, -hw, 0])}
    for lab, (base, off) in offsets.items():
        pts[lab] = _place(lumbar, r_trunk, np.add(base, off))
    sh_z, sh_y = body.length("shoulder_height") - z0, body.length("shoulder_half_width")
    for side, sign in (("left", 1.0), ("right", -1.0)):
        shoulder = _place(lumbar, r_trunk, [dx - 0.005, sign * sh_y, sh_z])
        pts[f"{side[0].upper()}SHO"] = lms[f"shoulder_{side}"] = shoulder
        _arm(side, sign, shoulder, r_trunk, body, pose, pts, lms)
    _leg("left", 1.0, hip_l, pose.left_ankle_m, body, pts, lms, static)
    _leg("right", -1.0, hip_r, right_ankle, body, pts, lms, static)
    for i, local in enumerate(PLATFORM_LOCAL_M, start=1):
        pts[f"PLT{i}"] = np.tile(local, (n, 1))
    shift = np.concatenate([platform_xy_m, np.zeros((n, 1))], axis=1)
    return ({k: v + shift for k, v in lms.items()}, {k: v + shift for k, v in pts.items()})


def neutral_pose(body: Body, n: int = 1) -> Pose:
    """Upright pose with both feet on the platform, arms hanging, elbows slightly flexed."""
    sin_leg = (body.stance_width_m - body.hip_width_m) / (2 * body.leg_length_m)
    z = np.zeros(n)
    left_ankle = np.tile([0.0, 0.5 * body.stance_width_m, body.length("ankle_height")], (n, 1))
    arms = {"left": z + 0.0, "right": z + 0.0}
    return Pose(theta_leg=z.copy(), theta_hat=z.copy(), phi_rleg=z + np.arcsin(sin_leg),
                phi_pelvis=z + np.pi / 2, phi_trunk=z.copy(), left_ankle_m=left_ankle,
                arm_flex=dict(arms), arm_abd={"left": z + REST_ABDUCTION_RAD,
                                              "right": z + REST_ABDUCTION_RAD},
                elbow_flex={"left": z + body.elbow_rad, "right": z + body.elbow_rad})
