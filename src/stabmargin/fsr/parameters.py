"""Numeric parameters of the six-body model from the model file (``config/ocp_model.yaml``):
Winter segment fractions to masses, lengths and inertias; joint torque limits, stiffness, ranges
of motion; activation dynamics. ``read_model_config`` applies checked dotted-path overrides."""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import yaml

from .rules import omega0_per_s

ACTUATORS = ("R_ankle_ev", "R_ankle_inv", "R_hip_abd", "R_hip_add",
             "L_hip_abd", "L_hip_add", "L_ankle_ev", "L_ankle_inv")
JOINT_KIND = ("ankle", "hip", "hip", "ankle")


@dataclass
class Params:
    """Numeric model parameters (SI). Arrays of bodies are indexed 1..6 with index 0 unused."""

    m: np.ndarray          # (7,) masses, kg
    length: np.ndarray     # (7,) segment lengths l_i, m (l4 = hip width, l6 = ankle height)
    lc: np.ndarray         # (7,) origin->CoM along the segment, m (lc4 = lc4,3)
    lc4_perp: float        # lc4,2: trunk CoM perpendicular to the hip line, m
    inertia: np.ndarray    # (7,) about the AP axis through the CoM, kg m^2
    g: float
    height_m: float
    body_mass_kg: float
    foot_width_m: float
    stance_width_m: float
    omega0_per_s: float
    com_height_m: float
    stiffness: np.ndarray  # (4,) N m/rad
    damping: np.ndarray    # (4,) N m s/rad
    torque_max: np.ndarray  # (8,) N m, order ACTUATORS
    rom_lo: np.ndarray     # (4,) rad, relative angle lower bounds
    rom_hi: np.ndarray     # (4,) rad
    rest_angle: np.ndarray  # (4,) rad, spring rest (upright at cbar = 0.5)
    t_act_s: float
    t_deact_s: float
    eta: float
    raw: dict = field(default_factory=dict, repr=False)

    @property
    def ankle_height_m(self) -> float:
        return float(self.length[6])

    @property
    def bos_width_m(self) -> float:
        """l_B: distance between the lateral foot edges (hip width + foot width), m."""
        return self.stance_width_m + self.foot_width_m


def derive_segments(cfg: dict) -> dict:
    """Segment masses, lengths, CoM locations and inertias from Winter fractions (see YAML)."""
    H, mB, w = cfg["body"]["height_m"], cfg["body"]["mass_kg"], cfg["winter"]
    h_gt, h_kn = w["greater_trochanter_height_frac"] * H, w["knee_height_frac"] * H
    h_an = w["ankle_height_frac"] * H
    th, sh = w["thigh"], w["shank"]
    m_th, m_sh = th["mass_frac"] * mB, sh["mass_frac"] * mB
    L_th, L_sh = h_gt - h_kn, h_kn - h_an
    z_th, z_sh = h_gt - th["com_frac_prox"] * L_th, h_kn - sh["com_frac_prox"] * L_sh
    m_leg = m_th + m_sh
    z_leg = (m_th * z_th + m_sh * z_sh) / m_leg
    # Winter radii of gyration about each CoM, then Steiner to the combined leg CoM
    i_leg = (m_th * (th["rgyr_frac_com"] * L_th) ** 2 + m_th * (z_th - z_leg) ** 2
             + m_sh * (sh["rgyr_frac_com"] * L_sh) ** 2 + m_sh * (z_sh - z_leg) ** 2)
    wf, wp = w["foot_width_frac"] * H, w["pelvis_width_frac"] * H
    m_ft = w["foot"]["mass_frac"] * mB
    i_ft = m_ft * (wf ** 2 + h_an ** 2) / 12.0          # uniform box, frontal plane
    m_hat = w["hat"]["mass_frac"] * mB
    i_hat = m_hat * (wp ** 2 + (H - h_gt) ** 2) / 12.0  # box: hip width x hip-to-vertex
    if cfg.get("hat_com_mode", "match_com_height") == "winter":
        z_hat = h_gt + w["hat"]["com_frac_gt_to_gh"] * (w["hat"]["shoulder_height_frac"] * H - h_gt)
    else:  # CoM height of the upright model = Table 6.1 c_z
        rest = 2 * m_leg * z_leg + 2 * m_ft * h_an / 2
        z_hat = (mB * cfg["body"]["com_height_m"] - rest) / m_hat
    L_leg = h_gt - h_an
    return dict(
        m=np.array([0, cfg["body"]["platform_mass_kg"], m_ft, m_leg, m_hat, m_leg, m_ft]),
        length=np.array([0, 0, 0, L_leg, wp, L_leg, h_an]),
        lc=np.array([0, 0, h_an / 2, z_leg - h_an, wp / 2, h_gt - z_leg, h_an / 2]),
        lc4_perp=z_hat - h_gt,
        inertia=np.array([0, 0, i_ft, i_leg, i_hat, i_leg, i_ft]),
        foot_width_m=wf, stance_width_m=wp)


def read_model_config(path: str | Path | None = None, overrides: dict | None = None) -> dict:
    """The parsed parameter YAML with dotted-path overrides applied, e.g.
    ``{"joints.hip.peak_torque_Nm_per_kg.positive": 1.8, "fsr.starts_per_point": 1}``.

    An override must name an existing key: a typo is an error, not a silently ignored setting.
    """
    path = Path(path or default_config_path())
    return apply_overrides(yaml.safe_load(path.read_text()), overrides, path)


def apply_overrides(cfg: dict, overrides: dict | None, path="the model file") -> dict:
    """``cfg`` (a parsed model file, changed in place and returned) with checked dotted-path
    overrides (see :func:`read_model_config`); ``path`` names the file in the errors."""
    for dotted, value in (overrides or {}).items():
        *parents, key = dotted.split(".")
        node = cfg
        for part in parents:
            node = node.get(part) if isinstance(node, dict) else None
            if node is None:
                break
        if not isinstance(node, dict) or key not in node:
            raise KeyError(f"{path}: override '{dotted}' names no existing parameter")
        old = node[key]
        is_number = lambda v: isinstance(v, (int, float)) and not isinstance(v, bool)  # noqa: E731
        if is_number(old) and not (is_number(value) or value is None) or \
                isinstance(old, bool) and not isinstance(value, bool) or \
                isinstance(old, list) and not isinstance(value, list):
            raise ValueError(f"{path}: override '{dotted}' = {value!r} ({type(value).__name__}) "
                             f"where the model file has {old!r} ({type(old).__name__})")
        node[key] = value
    _check_stated_omega0(cfg, overrides or {}, path)
    return cfg


#: body quantities that ω0 depends on: changing one under the ``stated`` rule leaves ω0 stale
OMEGA0_INPUTS = ("body.height_m", "body.com_height_m", "body.gravity_m_s2",
                 "winter.greater_trochanter_height_frac")


def _check_stated_omega0(cfg: dict, overrides: dict, path) -> None:
    """``stated`` keeps the file's ω0 whatever the body: with overrides of the body it would be
    silently stale, so that combination must say which ω0 it means."""
    if cfg["body"].get("omega0_rule", "stated") != "stated" or "body.omega0_per_s" in overrides:
        return
    changed = [k for k in OMEGA0_INPUTS if k in overrides]
    if changed:
        raise ValueError(f"{path}: overrides of {', '.join(changed)} change the body, but "
                         f"body.omega0_rule 'stated' keeps omega0 = {cfg['body']['omega0_per_s']} "
                         "1/s; set body.omega0_rule to leg_factor or com_height (derived from "
                         "the body), or override body.omega0_per_s too")


def load_params(path: str | Path | None = None, overrides: dict | None = None) -> Params:
    """Read the YAML parameter file (default ``config/ocp_model.yaml``) into :class:`Params`."""
    return params_from_dict(read_model_config(path, overrides))


def params_from_dict(cfg: dict) -> Params:
    """:class:`Params` from an already parsed configuration dictionary."""
    seg, b, jt = derive_segments(cfg), cfg["body"], cfg["joints"]
    mgcz = b["mass_kg"] * b["gravity_m_s2"] * b["com_height_m"]
    j = [jt[k] for k in JOINT_KIND]
    tmax = np.ravel([[x["peak_torque_Nm_per_kg"]["positive"] * b["mass_kg"],
                      x["peak_torque_Nm_per_kg"]["negative"] * b["mass_kg"]] for x in j])
    a = cfg["activation"]
    return Params(**seg, g=b["gravity_m_s2"], height_m=b["height_m"], body_mass_kg=b["mass_kg"],
                  omega0_per_s=omega0_per_s(cfg), com_height_m=b["com_height_m"],
                  stiffness=np.array([x["stiffness_frac_mgcz"] * mgcz for x in j]),
                  damping=np.array([x["damping_Nms_per_rad"] for x in j]),
                  torque_max=tmax,
                  rom_lo=np.array([-x["range_rad"]["negative"] for x in j]),
                  rom_hi=np.array([x["range_rad"]["positive"] for x in j]),
                  rest_angle=np.zeros(4), t_act_s=a["t_act_s"], t_deact_s=a["t_deact_s"],
                  eta=a["eta"], raw=cfg)


def default_config_path() -> Path:
    from stabmargin.config import checkout_file
    return checkout_file("config/ocp_model.yaml")
