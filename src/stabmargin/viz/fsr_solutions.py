"""Rerun recordings of FSR solutions: the six-body model animated with CoM, CoP, joint torques and
the phase-space path against the FSR boundary.

A solution is stored by ``fsr solve --solutions-dir`` (``study2.fsr_run.save_solution``) as ``<condition>[_<start rule>]_<bound>_<cbar>.npz``
with the node times ``t`` (n,), states ``X`` (18, n: q, q̇, activations) and controls ``U`` (8, n).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from stabmargin.fsr.model import Model

#: model point -> recording name; the model's x axis is lateral (+ left), its y axis vertical
POINTS = {"ankle_r": "right_ankle", "hip_r": "right_hip", "hip_l": "left_hip",
          "ankle_l": "left_ankle", "sole_l": "left_foot_sole", "sole_r": "right_foot_sole",
          "com4": "trunk_com"}
LINKS = (("platform", "right_ankle"), ("right_ankle", "right_hip"), ("right_hip", "left_hip"),
         ("left_hip", "left_ankle"), ("left_ankle", "left_foot_sole"),
         ("right_hip", "trunk_com"), ("left_hip", "trunk_com"))
TORQUES = ("right_ankle", "right_hip", "left_hip", "left_ankle")
#: the same for a model standing on the left foot (S'): its chain starts at the left ankle
LINKS_LEFT_STANCE = (("platform", "left_ankle"), ("left_ankle", "left_hip"),
                     ("left_hip", "right_hip"), ("right_hip", "right_ankle"),
                     ("right_ankle", "right_foot_sole"),
                     ("right_hip", "trunk_com"), ("left_hip", "trunk_com"))
TORQUES_LEFT_STANCE = ("left_ankle", "left_hip", "right_hip", "right_ankle")


def solution_arrays(model: Model, t: np.ndarray, X: np.ndarray) -> dict:
    """Per-node model points (y, z), CoM, CoP, joint torques and phase-space coordinates."""
    p = model.p
    q, dq, act = X[0:5].T, X[5:10].T, X[10:18].T
    ddq = np.gradient(dq, t, axis=0)
    names = [POINTS[n] for n in model.point_names if n in POINTS]
    pts = {name: np.zeros((len(t), 2)) for name in ["platform", *names]}
    joint_names = TORQUES if model.stance == "right" else TORQUES_LEFT_STANCE
    com, cop, torques = np.zeros((len(t), 2)), np.zeros(len(t)), np.zeros((len(t), 4))
    com_vel = np.zeros(len(t))
    for k in range(len(t)):
        P = np.asarray(model.f_points(q[k]))
        for i, name in enumerate(model.point_names):
            if name in POINTS:
                pts[POINTS[name]][k] = P[:, i]
        pts["platform"][k] = (q[k, 0] + model.stance_offset_m, 0.0)   # under the stance foot
        c, cd, _ = (np.asarray(v).ravel() for v in model.f_com(q[k], dq[k], ddq[k]))
        com[k], com_vel[k] = c, cd[0]
        force, moment = (np.asarray(v).ravel() for v in model.f_ground(q[k], dq[k], ddq[k]))
        # the net ground reaction acts at (x_cop, 0): its moment about the origin is x_cop·F_z
        cop[k] = moment[0] / force[1] if abs(force[1]) > 1e-9 else np.nan
        torques[k] = np.asarray(model.joint_torques(q[k], dq[k], act[k])).ravel()
    c_bar = (com[:, 0] - q[:, 0] + 0.5 * p.foot_width_m) / p.bos_width_m
    xcom_velocity_m = (com_vel - dq[:, 0]) / p.omega0_per_s
    return {"points": pts, "com": com, "cop": cop, "c_bar": c_bar,
            "xcom_velocity_m": xcom_velocity_m,
            "torques": {name: torques[:, j] for j, name in enumerate(joint_names)}}


def record_solutions(model: Model, solution_files: list[Path], continuous: pd.DataFrame,
                     out_dir: Path) -> list[dict]:
    """One .rrd per stored solution, with the condition's continuous FSR as the boundary.

    ``model`` is the right-stance model; a solution of a left-stance condition (S') is drawn
    with the left-stance model of the same parameters.
    """
    from stabmargin.viz.fsr import write_fsr_recording
    from stabmargin.fsr.conditions import make_condition

    by_stance = {"right": model}

    out_dir.mkdir(parents=True, exist_ok=True)
    index = []
    for path in sorted(solution_files):
        sol = np.load(path)
        condition = str(sol["condition"])
        stance = make_condition(condition, model.p.raw).stance
        if stance not in by_stance:
            by_stance[stance] = Model(model.p, stance=stance)
        arrays = solution_arrays(by_stance[stance], sol["t"], sol["X"])
        table = continuous
        rule = str(sol["start_state"]) if "start_state" in sol else "none"
        if "start_state" in continuous.columns:  # one table per rule; S'/S'' in every one
            rules = continuous["start_state"].unique()
            table = continuous[continuous["start_state"] == (rule if rule in rules else rules[0])]
        column = condition if condition in table.columns else "Hof"
        boundary = (table["cbar"].to_numpy(), table[column].to_numpy())
        rrd = out_dir / f"{path.stem}.rrd"
        write_fsr_recording(rrd, time_s=sol["t"], body_points_m=arrays["points"],
                            com_m=arrays["com"], cop_m=arrays["cop"], joint_torques_nm=arrays["torques"],
                            phase_path=(arrays["c_bar"], arrays["xcom_velocity_m"]),
                            fsr_boundary=boundary, label=f"FSR {condition} {sol['bound']} c̄={float(sol['cbar']):g}",
                            links=LINKS if stance == "right" else LINKS_LEFT_STANCE,
                            recording_id=path.stem)
        index.append({"participant": "FSR", "trial": path.stem, "condition": condition,
                      "direction": str(sol["bound"]), "file": rrd.name})
    return index


def record_command(args) -> int:
    """``fsr record``: a recording of every stored solution and their ``index.json``."""
    from stabmargin.fsr.model import Model
    from stabmargin.fsr.parameters import load_params, params_from_dict
    from stabmargin.io.tables import write_json_atomic

    cfg = load_params(args.config).raw
    out = Path(args.out_dir)
    files = [f for p in map(Path, args.solutions)
             for f in (sorted(p.glob("*.npz")) if p.is_dir() else [p])]
    index = record_solutions(Model(params_from_dict(cfg)), files, pd.read_csv(args.continuous), out)
    write_json_atomic({"recordings": index}, out / "index.json")
    print(f"fsr record: {len(index)} recordings -> {out}")
    return 0
