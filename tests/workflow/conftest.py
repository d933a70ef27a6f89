"""Fixtures of the workflow tests: a copy of the workflow and one shared end-to-end run."""
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

BIN = Path(sys.executable).parent
ENV = {**os.environ, "PATH": f"{BIN}{os.pathsep}{os.environ.get('PATH', '')}"}


def snakemake(cwd, *args, check=True):
    result = subprocess.run([str(BIN / "snakemake"), *args], cwd=cwd, env=ENV,
                            capture_output=True, text=True)
    if check and result.returncode != 0:
        raise AssertionError(f"snakemake {' '.join(args)} failed:\n{result.stdout}\n{result.stderr}")
    return result


def copy_workflow(root, dest):
    for part in ("Snakefile", "workflow", "config", "data/real"):
        src, dst = root / part, dest / part
        if src.is_dir():
            shutil.copytree(src, dst)
        else:
            dst.parent.mkdir(parents=True, exist_ok=True)
            shutil.copy(src, dst)


@pytest.fixture()
def workdir(root, tmp_path):
    """A copy of the workflow with the real Plug-in Gait example data."""
    copy_workflow(root, tmp_path)
    return tmp_path


@pytest.fixture(scope="session")
def pig_run(root, tmp_path_factory):
    """One end-to-end run of the Plug-in Gait example, shared by the tests that inspect it."""
    workdir = tmp_path_factory.mktemp("pig")
    copy_workflow(root, workdir)
    snakemake(workdir, "--cores", "2", "--configfile", "config/config.plugin_gait.yaml")
    return workdir
