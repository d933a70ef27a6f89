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


# `make test` runs the suite on two xdist workers (`-n 2 --dist loadgroup --no-loadscope-reorder`).
# A group runs on one worker, so a fixture shared across files (the two end-to-end workflow runs)
# or within a file (module fixtures such as a generated cohort) is built once. Groups are handed
# out in collection order; the longest ones go first so both workers finish together.
SHARED_RUNS = ("reduced_run", "pig_run")
LONGEST_FIRST = ("reduced_run", "tests/workflow/test_rerun.py", "tests/workflow/test_slurm.py",
                 "pig_run", "tests/workflow/test_vendor_export.py")  # its own run, ~1 min


@pytest.hookimpl(tryfirst=True)  # before xdist reads the marks
def pytest_collection_modifyitems(config, items):
    def group(item):
        params = getattr(getattr(item, "callspec", None), "params", {})
        shared = [f for f in SHARED_RUNS if f in item.fixturenames or params.get("run") == f]
        return shared[0] if shared else item.nodeid.split("::")[0]

    groups = {item.nodeid: group(item) for item in items}
    for item in items:
        item.add_marker(pytest.mark.xdist_group(groups[item.nodeid]))
    rank = {g: i for i, g in enumerate(LONGEST_FIRST)}
    items.sort(key=lambda item: rank.get(groups[item.nodeid], len(rank)))  # stable: file order
