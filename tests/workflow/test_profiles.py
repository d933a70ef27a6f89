"""The workflow profiles parse (a misspelt key is an `unrecognized arguments` error) and plan the
Plug-in Gait example. The SLURM run itself is in test_slurm.py."""
import importlib.util

import pytest

# The same copy-of-the-workflow fixture and snakemake runner as the workflow tests.
from test_workflow import snakemake, workdir  # noqa: F401


@pytest.mark.parametrize("profile", ["default", "slurm"])
def test_profile_plans_the_example(workdir, profile):
    if profile == "slurm" and importlib.util.find_spec("snakemake_executor_plugin_slurm") is None:
        pytest.skip("snakemake-executor-plugin-slurm not installed (pip install -e '.[slurm]')")
    result = snakemake(workdir, "-n", "--workflow-profile", f"workflow/profiles/{profile}",
                       "--configfile", "config/config.plugin_gait.yaml")
    text = result.stdout + result.stderr
    assert f"workflow specific profile workflow/profiles/{profile}" in text
    assert "process_participant" in text
