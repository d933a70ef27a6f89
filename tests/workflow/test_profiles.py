"""The workflow profiles parse (a misspelt key is an `unrecognized arguments` error) and plan the
Plug-in Gait example. The SLURM run itself is in test_slurm.py.

Self-contained (no imports from sibling test modules), so it does not depend on how the test
directory is laid out as a package."""
import importlib.util
import subprocess
import sys
from pathlib import Path

import pytest
from helpers.sandbox import copy_workflow, workflow_env

ROOT = Path(__file__).resolve().parents[2]
BIN = Path(sys.executable).parent
# jobs run this checkout's code (SLURM jobs inherit the environment: sbatch --export=ALL)
ENV = workflow_env(ROOT)


@pytest.mark.parametrize("profile", ["default", "slurm"])
def test_profile_plans_the_example(tmp_path, profile):
    if profile == "slurm" and importlib.util.find_spec("snakemake_executor_plugin_slurm") is None:
        pytest.skip("snakemake-executor-plugin-slurm not installed (pip install -e '.[slurm]')")
    copy_workflow(tmp_path)
    r = subprocess.run([str(BIN / "snakemake"), "-n", "--workflow-profile", f"workflow/profiles/{profile}",
                        "--configfile", "config/config.plugin_gait.yaml"],
                       cwd=tmp_path, env=ENV, capture_output=True, text=True)
    text = r.stdout + r.stderr
    assert r.returncode == 0, text
    assert f"workflow specific profile workflow/profiles/{profile}" in text
    assert "process_participant" in text
