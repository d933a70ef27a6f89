"""Fixtures of the workflow tests: a copy of the workflow and one shared end-to-end run."""
import subprocess
import sys
from pathlib import Path

import pytest

from helpers.sandbox import copy_workflow, workflow_env

BIN = Path(sys.executable).parent
ENV = workflow_env()


def snakemake(cwd, *args, check=True):
    result = subprocess.run([str(BIN / "snakemake"), *args], cwd=cwd, env=ENV,
                            capture_output=True, text=True)
    if check and result.returncode != 0:
        raise AssertionError(f"snakemake {' '.join(args)} failed:\n{result.stdout}\n{result.stderr}")
    return result


@pytest.fixture()
def workdir(root, tmp_path):
    """A copy of the workflow with the real Plug-in Gait example data."""
    copy_workflow(tmp_path, root)
    return tmp_path


@pytest.fixture(scope="session")
def pig_run(root, tmp_path_factory):
    """One end-to-end run of the Plug-in Gait example, shared by the tests that inspect it."""
    workdir = tmp_path_factory.mktemp("pig")
    copy_workflow(workdir, root)
    snakemake(workdir, "--cores", "2", "--configfile", "config/config.plugin_gait.yaml")
    return workdir


@pytest.fixture(scope="session")
def reduced_run(root, tmp_path_factory):
    """The main job on its reduced configuration (3 simulated participants, coarse FSR)."""
    workdir = tmp_path_factory.mktemp("reduced")
    copy_workflow(workdir, root)
    snakemake(workdir, "--cores", "2", "--configfile", "config/config.yaml", "config/config.ci.yaml")
    return workdir
