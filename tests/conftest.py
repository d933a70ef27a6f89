from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "tests" / "data"


@pytest.fixture(scope="session")
def root() -> Path:
    return ROOT


@pytest.fixture(scope="session")
def data_dir() -> Path:
    return DATA


def pytest_configure(config):
    # Registered here so `-m slurm` / `-m "not slurm"` select without an "unknown marker" warning.
    config.addinivalue_line(
        "markers",
        "slurm: runs the workflow through a real single-node SLURM cluster on this machine "
        "(root; installs slurm-wlm + munge with apt-get if missing; STABMARGIN_SLURM_TEST=0/1 "
        "to force skip/run)",
    )
