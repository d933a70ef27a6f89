"""Cohort design: participants, trials, waveforms and per-trial random streams.

Seeds: ``SeedSequence(seed)`` spawns one child per participant (index order), each child one
grandchild per trial (design order) plus one for the participant's own draws, so a
participant's data depend only on the seed and its index.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .body import Body
from .waveforms import SquareWave

SHORT = {"forward": "fwd", "backward": "bwd", "left": "left", "right": "right"}


@dataclass
class Participant:
    """One simulated participant (SI units) and its controller parameters."""

    pid: str
    sex: str
    age_y: float
    body: Body
    params: dict = field(default_factory=dict)


@dataclass
class Trial:
    """One trial of the design."""

    participant: Participant
    name: str
    condition: str                 # static | quiet | perturbation
    direction: str = ""
    magnitude: str = ""
    n_frames: int = 0
    onset_frame: int = 0           # 1-based C3D frame of the first frame of acceleration
    capacity_m: float = 0.0        # counterbalance capacity in this trial (participant + jitter)
    wave: SquareWave | None = None
    rng: np.random.Generator | None = None

    @property
    def file(self) -> str:
        return f"{self.participant.pid}/{self.participant.pid}_{self.name}.c3d"


def trial_names(cfg: dict) -> list[tuple[str, str, str, str]]:
    """(name, condition, direction, magnitude) of every trial of one participant, in order."""
    names = [("static", "static", "", ""), ("quiet", "quiet", "", "")]
    for magnitude, block in cfg["perturbations"].items():
        for direction in block:
            for i in range(1, cfg["repeats"] + 1):
                names.append((f"{SHORT[direction]}_{magnitude}_{i}", "perturbation", direction,
                              magnitude))
    return names


def _participant(index: int, rng: np.random.Generator, cfg: dict) -> Participant:
    a = cfg["anthropometry"]
    sex = a["sexes"][index % len(a["sexes"])]
    h = a["height_m"][sex]
    height = float(rng.normal(h["mean"], h["sd"]))
    mass = float(rng.normal(a["bmi"]["mean"], a["bmi"]["sd"])) * height ** 2
    age = float(rng.normal(a["age_y"]["mean"], a["age_y"]["sd"]))
    probe = Body(height, mass, 0.0)
    width = probe.hip_width_m + rng.uniform(a["stance_width_extra_m"]["min"],
                                            a["stance_width_extra_m"]["max"])
    c = cfg["controller"]
    step = c["frontal"]["step"]
    params = {"delay_s": float(rng.normal(c["delay_s"]["mean"], c["delay_s"]["sd"])),
              "lean_rad": float(rng.normal(c["sagittal"]["lean_rad"]["mean"],
                                           c["sagittal"]["lean_rad"]["sd"])),
              "capacity_m": float(rng.uniform(step["capacity_m"]["min"], step["capacity_m"]["max"])),
              "elbow_rad": float(rng.normal(cfg["arms"]["elbow_rad"]["mean"],
                                            cfg["arms"]["elbow_rad"]["sd"]))}
    params.update(_variability(rng, cfg))      # drawn after the draws above: those stay as they were
    hjc = cfg["anthropometry"]["hjc_error_sd_m"]
    common = rng.normal(0.0, hjc, 3) / np.sqrt(2.0)    # mean of the two sides' errors
    width_error = float(rng.normal(0.0, hjc * np.sqrt(2.0)))   # left minus right lateral error
    params["hjc_error_m"] = (*(float(v) for v in common), width_error)
    # the stance width (ankle spacing) is where the feet were placed, not where the hip joint
    # centres are: it keeps its draw above, and the hip-centre error changes the legs' tilt
    return Participant(f"P{index + 1:02d}", sex, round(age, 1),
                       Body(round(height, 3), round(mass, 1), width, sex, params["hjc_error_m"],
                            params["elbow_rad"]), params)


def _variability(rng: np.random.Generator, cfg: dict) -> dict:
    """Between-participant differences in strategy mix, stiffness and reaction timing (the
    distributions and their sources are in ``config/cohort.yaml`` and ``docs/cohort.md``)."""
    hs = cfg["controller"]["sagittal"]["hip_strategy"]["preference"]
    stiff = cfg["controller"]["sagittal"]["stiffness_scale"]
    arms = cfg["arms"]
    return {"hip_preference": float(rng.uniform(hs["min"], hs["max"])),
            "stiffness_scale": float(np.clip(np.exp(rng.normal(0.0, stiff["log_sd"])),
                                             stiff["min"], stiff["max"])),
            "arm_gain_rad_per_mps": float(max(0.0, rng.normal(arms["flex_gain_rad_per_mps"]["mean"],
                                                               arms["flex_gain_rad_per_mps"]["sd"]))),
            "arm_delay_s": float(rng.normal(arms["delay_s"]["mean"], arms["delay_s"]["sd"]))}


def build(cfg: dict, n_participants: int | None = None) -> tuple[list[Participant], list[Trial]]:
    """Participants and trials of the cohort, each trial with its own random stream."""
    n = cfg["n_participants"] if n_participants is None else n_participants
    rate = cfg["rate_hz"]
    names = trial_names(cfg)
    people, trials = [], []
    for index, child in enumerate(np.random.SeedSequence(cfg["seed"]).spawn(n)):
        seeds = child.spawn(len(names) + 1)
        person = _participant(index, np.random.default_rng(seeds[-1]), cfg)
        people.append(person)
        for (name, condition, direction, magnitude), seed in zip(names, seeds[:-1]):
            rng = np.random.default_rng(seed)
            trial = Trial(person, name, condition, direction, magnitude, rng=rng)
            trial.n_frames = int(round(cfg["durations_s"][condition] * rate))
            if condition == "perturbation":
                pre = rng.uniform(cfg["pre_onset_s"]["min"], cfg["pre_onset_s"]["max"])
                trial.onset_frame = int(round(pre * rate)) + 1
                w = cfg["perturbations"][magnitude][direction]
                trial.wave = SquareWave(w["accel_mps2"], w["velocity_mps"], w["displacement_m"],
                                        onset_s=(trial.onset_frame - 1) / rate)
            jitter = cfg["controller"]["frontal"]["step"]["capacity_trial_sd_m"]
            trial.capacity_m = person.params["capacity_m"] + float(rng.normal(0.0, jitter))
            trials.append(trial)
    return people, trials
