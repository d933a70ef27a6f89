"""Shared fixtures: one participant of the cohort generated once per test session."""
from __future__ import annotations

import pytest

from stabmargin.cohort.generate import generate, load_config


@pytest.fixture(scope="session")
def cohort_cfg():
    return load_config()


@pytest.fixture(scope="session")
def cohort_dir(tmp_path_factory, cohort_cfg):
    out = tmp_path_factory.mktemp("cohort")
    generate(out, cohort_cfg, n_participants=1, log=lambda *a: None)
    return out
