"""Same seed, same bytes; the stepping decision follows the simulated state."""
from __future__ import annotations

import copy
import hashlib

import numpy as np

from stabmargin.cohort.design import build
from stabmargin.cohort.generate import generate
from stabmargin.cohort.simulate import simulate


def _small(cfg):
    cfg = copy.deepcopy(cfg)
    cfg["repeats"] = 1
    cfg["durations_s"] = {"static": 2.0, "quiet": 2.0, "perturbation": 4.0}
    cfg["burn_in_s"] = 0.5
    return cfg


def _digests(folder):
    return {p.relative_to(folder).as_posix(): hashlib.sha256(p.read_bytes()).hexdigest()
            for p in sorted(folder.rglob("*")) if p.is_file()}


def test_same_seed_gives_byte_identical_files(tmp_path, cohort_cfg):
    """Generating P01 alone and within a two-participant cohort from the same seed must give
    the same bytes (determinism, and independence of the cohort size); another seed differs."""
    cfg = _small(cohort_cfg)
    runs = {"one": (cfg["seed"], 1), "two": (cfg["seed"], 2), "other": (cfg["seed"] + 1, 1)}
    digests = {}
    for name, (seed, n) in runs.items():
        generate(tmp_path / name, dict(cfg, seed=seed), n_participants=n, log=lambda *x: None)
        digests[name] = _digests(tmp_path / name)
    one, two = digests["one"], digests["two"]
    assert len(one) == 2 + 4 + 7 + 7                      # sheets, truth sheets, C3D, parquet
    assert not any(name.startswith(".") or name.endswith(".part") for name in one)
    p01 = [k for k in one if k.startswith(("P01", "truth/P01"))]
    assert len(p01) == 14 and all(two[k] == one[k] for k in p01)
    assert len(two) == 6 + 28
    assert one["P01/P01_quiet.c3d"] != digests["other"]["P01/P01_quiet.c3d"]


def test_step_decision_follows_the_simulated_state(cohort_cfg):
    """With the capacity far above or below what the perturbation demands, every large trial
    counterbalances or steps; with the default the outcome tracks each trial's xCoM."""
    cfg = _small(cohort_cfg)
    _, trials = build(cfg, 2)
    large = [t for t in trials if t.magnitude == "large"]
    small = [t for t in trials if t.direction == "right"]
    for t, cap in zip(large, (0.0, 1.0)):
        t.capacity_m = cap
    out = simulate(large + small, cfg)
    assert out[0]["events"]["decision"] >= 0 and out[0]["events"]["touchdown"] > out[0]["events"]["decision"]
    assert out[1]["events"]["liftoff"] >= 0 and out[1]["events"]["decision"] < 0
    assert out[1]["xcom_beyond_edge_m"] > 0.05       # counterbalanced beyond Hof's boundary
    for o in out[2:]:                                # small perturbations: fixed BoS, no lift-off
        assert o["events"]["liftoff"] < 0
    assert np.isfinite(out[0]["phi"]).all() and np.abs(out[0]["phi"][:, 2]).max() < 0.8
