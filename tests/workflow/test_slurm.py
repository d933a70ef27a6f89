"""The workflow through a real single-node SLURM cluster gives the same tables as a local run.

Runs `workflow/scripts/slurm_cluster.sh start` (apt-get install of slurm-wlm + munge if missing,
munged/slurmctld/slurmd started by hand) unless a cluster already answers, runs the Plug-in Gait
example once with the slurm workflow profile and once locally, each in its own copy of the
workflow, compares every output, and stops only the daemons it started.

When it runs:
  STABMARGIN_SLURM_TEST=1   always; anything missing is a failure, not a skip
  STABMARGIN_SLURM_TEST=0   never
  unset                     when the slurm executor plugin is installed and either a cluster
                            already answers or we are root with apt-get (fresh CI containers)
Select or deselect it with `-m slurm` / `-m "not slurm"`.
"""
import importlib.util
import os
import re
import shutil
import signal
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest
import yaml
from helpers.sandbox import copy_workflow, workflow_env

pytestmark = pytest.mark.slurm

ROOT = Path(__file__).resolve().parents[2]
SCRIPT = ROOT / "workflow" / "scripts" / "slurm_cluster.sh"
CONFIG = "config/config.plugin_gait.yaml"
BIN = Path(sys.executable).parent
# jobs run this checkout's code (SLURM jobs inherit the environment: sbatch --export=ALL)
ENV = workflow_env(ROOT)
# Generous: the run takes 40-110 s here; the limit only stops a wedged cluster (e.g. a job
# pending forever because it asks for more than the node has) from hanging the suite.
RUN_TIMEOUT_S = 600
# Output kinds that legitimately differ between two identical runs; compared by presence only:
# Rerun recordings carry a random recording id and compressed chunks.
PRESENCE_ONLY = (".rrd",)
# An HTML report states when it was generated.
GENERATED_AT = re.compile(r"Generated \d{4}-\d\d-\d\d \d\d:\d\d(:\d\d)? UTC")


def _cluster_answers() -> bool:
    if shutil.which("sinfo") is None:
        return False
    r = subprocess.run(["sinfo", "-h", "-N", "-o", "%t"], capture_output=True, text=True,
                       timeout=10)
    return r.returncode == 0 and r.stdout.split()[:1] in (["idle"], ["mix"], ["alloc"])


def _why_not() -> str | None:
    """Why the test cannot run here (None: it can)."""
    if importlib.util.find_spec("snakemake_executor_plugin_slurm") is None:
        return "snakemake-executor-plugin-slurm not installed (pip install -e '.[slurm]')"
    if _cluster_answers():
        return None
    if os.geteuid() != 0:
        return "no SLURM cluster answers and not root (needed to install and start one)"
    if shutil.which("slurmctld") is None and shutil.which("apt-get") is None:
        return "slurm-wlm not installed and no apt-get to install it"
    return None


@pytest.fixture(scope="module")
def slurm_cluster():
    mode = os.environ.get("STABMARGIN_SLURM_TEST", "")
    if mode == "0":
        pytest.skip("STABMARGIN_SLURM_TEST=0")
    reason = _why_not()
    if reason:
        if mode == "1":
            pytest.fail(f"STABMARGIN_SLURM_TEST=1 but {reason}")
        pytest.skip(reason)
    if _cluster_answers():
        yield "existing"  # not ours: leave it running
        return
    # A state dir of our own so that a cluster someone started by hand with the script (default
    # state dir) is never stopped by the test.
    state = Path(f"/tmp/stabmargin-slurm-test-{os.getpid()}")
    env = {**ENV, "STABMARGIN_SLURM_STATE": str(state)}
    start = subprocess.run([str(SCRIPT), "start"], env=env, capture_output=True, text=True,
                           timeout=600)
    if start.returncode != 0:
        pytest.fail(f"slurm_cluster.sh start failed:\n{start.stdout}\n{start.stderr}")
    try:
        yield "started"
    finally:
        stop = subprocess.run([str(SCRIPT), "stop"], env=env, capture_output=True, text=True,
                              timeout=300)
        assert stop.returncode == 0, f"slurm_cluster.sh stop failed:\n{stop.stdout}\n{stop.stderr}"


def _snakemake(cwd: Path, *args: str) -> str:
    """Run snakemake; on a timeout send SIGINT first so the slurm executor cancels its jobs."""
    proc = subprocess.Popen([str(BIN / "snakemake"), *args], cwd=cwd, env=ENV,
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        out, _ = proc.communicate(timeout=RUN_TIMEOUT_S)
    except subprocess.TimeoutExpired:
        proc.send_signal(signal.SIGINT)
        try:
            out, _ = proc.communicate(timeout=60)
        except subprocess.TimeoutExpired:
            proc.kill()
            out, _ = proc.communicate()
        raise AssertionError(f"snakemake {' '.join(args)} timed out after {RUN_TIMEOUT_S}s:\n{out}")
    if proc.returncode != 0:
        logs = "\n".join(f"--- {p}\n{p.read_text()}"
                         for p in sorted((cwd / ".snakemake/slurm_logs").rglob("*.log")))
        raise AssertionError(f"snakemake {' '.join(args)} failed ({proc.returncode}):\n{out}\n{logs}")
    return out


def _outputs(workdir: Path) -> dict[str, Path]:
    """Files under results/ and reports/ by relative path; logs are run-specific, not results."""
    return {str(p.relative_to(workdir)): p
            for top in ("results", "reports") for p in sorted((workdir / top).rglob("*"))
            if p.is_file() and "logs" not in p.relative_to(workdir).parts}


def _node_cpus() -> int:
    r = subprocess.run(["sinfo", "-h", "-o", "%c"], capture_output=True, text=True, timeout=10)
    return int(r.stdout.split()[0].rstrip("+"))


def _text(path: Path, workdir: Path) -> str:
    text = path.read_text().replace(f"{workdir}{os.sep}", "")
    return GENERATED_AT.sub("Generated <time>", text) if path.suffix == ".html" else text


def _normalised(df: pd.DataFrame, workdir: Path) -> pd.DataFrame:
    """Paths inside the work dir made relative (the only legitimate difference), rows sorted."""
    prefix = f"{workdir}{os.sep}"
    df = df.copy()
    for col in df.columns:
        if df[col].dtype == object or pd.api.types.is_string_dtype(df[col]):
            df[col] = df[col].map(lambda v: v.removeprefix(prefix) if isinstance(v, str) else v)
    if len(df) and len(df.columns):
        df = df.sort_values(list(df.columns), kind="stable", na_position="last")
    return df.reset_index(drop=True)


def test_slurm_run_matches_local_run(slurm_cluster, tmp_path):
    on_slurm = copy_workflow(tmp_path / "slurm")
    local = copy_workflow(tmp_path / "local")

    # The profile as shipped, except that a group job may not ask for more CPUs than this
    # node has (the profile's `cores` caps a submitted job's CPUs; a bigger request would pend
    # forever on a small test node).
    profile = yaml.safe_load((ROOT / "workflow/profiles/slurm/config.yaml").read_text())
    cores = min(int(profile["cores"]), _node_cpus())
    out = _snakemake(on_slurm, "--workflow-profile", "workflow/profiles/slurm",
                     "--configfile", CONFIG, "--cores", str(cores))
    # The run really went through sbatch, and the per-participant jobs of group "trials" (two
    # participants: at most 5 components) went into ONE submission (group-components trials=5).
    submitted = [line for line in out.splitlines() if "has been submitted with SLURM jobid" in line]
    group_lines = [line for line in submitted if "/group_trials_" in line]
    assert submitted, out
    assert len(group_lines) == 1, out
    assert not any("/rule_process_participant/" in line for line in submitted), out

    _snakemake(local, "--cores", "2", "--configfile", CONFIG)

    slurm_files, local_files = _outputs(on_slurm), _outputs(local)
    assert slurm_files.keys() == local_files.keys()
    assert any(name.endswith("trial_outcomes.parquet") for name in local_files)
    for name, local_path in local_files.items():
        slurm_path = slurm_files[name]
        if name.endswith(".parquet"):
            a = _normalised(pd.read_parquet(slurm_path), on_slurm)
            b = _normalised(pd.read_parquet(local_path), local)
        elif name.endswith((".csv", ".tsv")):
            sep = "\t" if name.endswith(".tsv") else ","
            a = _normalised(pd.read_csv(slurm_path, sep=sep), on_slurm)
            b = _normalised(pd.read_csv(local_path, sep=sep), local)
        elif name.endswith((".yaml", ".yml")):
            assert yaml.safe_load(slurm_path.read_text()) == yaml.safe_load(local_path.read_text()), name
            continue
        elif name.endswith(PRESENCE_ONLY):
            assert slurm_path.stat().st_size > 0 and local_path.stat().st_size > 0, name
            continue
        elif name.endswith((".html", ".json", ".txt", ".md", ".tex")):
            assert _text(slurm_path, on_slurm) == _text(local_path, local), name
            continue
        else:
            assert slurm_path.read_bytes() == local_path.read_bytes(), name
            continue
        # Same code, same inputs, same machine: equal to the last bit, dtypes included.
        pd.testing.assert_frame_equal(a, b, check_exact=True, obj=name)

    # And a second SLURM invocation submits nothing.
    again = _snakemake(on_slurm, "--workflow-profile", "workflow/profiles/slurm",
                       "--configfile", CONFIG, "-n")
    assert "Nothing to be done" in again, again


# The subject-specific FSRs through SLURM: one job per participant x condition x rule, which is
# what a cluster spreads over nodes. A reduced cohort (2 participants, one c̄ per condition, no
# trial guess) keeps the run short; everything the FSR jobs need upstream runs through SLURM too.
SUBJECT_CONFIG = {"cohort": {"n_participants": 2},
                  "fsr": {"trial_guess": None, "start_states": ["free"],
                          "overrides": {"fsr.cbar_S": [1.0], "fsr.cbar_single": [1.0],
                                        "fsr.cbar_perturbation": [1.0],
                                        "fsr.starts_per_point": 1}}}
SUBJECT_TARGETS = ("results/ci/fsr/subjects/fsr_points.csv",
                   "results/ci/fsr/subjects/fsr_continuous.csv",
                   "results/ci/fsr/subjects/bodies.csv")


def test_subject_specific_fsr_jobs_on_slurm_match_the_local_run(slurm_cluster, tmp_path):
    """What they need upstream (cohort, trial chain, bodies) runs once, locally; two copies of
    that run then solve the subject-specific FSRs, one through SLURM, one locally."""
    base = copy_workflow(tmp_path / "base")
    (base / "subjects.yaml").write_text(yaml.safe_dump(SUBJECT_CONFIG))
    config = ["--configfile", "config/config.yaml", "config/config.ci.yaml", "subjects.yaml"]
    _snakemake(base, "results/ci/fsr/subjects/bodies.csv", "results/ci/fsr/ocp_model.resolved.yaml",
               "--cores", "2", *config)
    runs = {where: Path(shutil.copytree(base, tmp_path / where, symlinks=True))
            for where in ("slurm", "local")}
    profile = yaml.safe_load((ROOT / "workflow/profiles/slurm/config.yaml").read_text())
    cores = min(int(profile["cores"]), _node_cpus())
    out = _snakemake(runs["slurm"], *SUBJECT_TARGETS, "--workflow-profile",
                     "workflow/profiles/slurm", "--cores", str(cores), *config)
    submitted = [line for line in out.splitlines() if "has been submitted with SLURM jobid" in line]
    # 2 participants x (S, Pmid, Ppeak) x 1 rule, each its own submission; nothing upstream again
    assert len([s for s in submitted if "rule_fsr_subject_solve" in s]) == 6, out
    assert not [s for s in submitted if "fsr_subject" not in s], out
    _snakemake(runs["local"], *SUBJECT_TARGETS, "--cores", "2", *config)
    for name in SUBJECT_TARGETS:
        a = _normalised(pd.read_csv(runs["slurm"] / name), runs["slurm"])
        b = _normalised(pd.read_csv(runs["local"] / name), runs["local"])
        pd.testing.assert_frame_equal(a, b, check_exact=True, obj=name)
    points = pd.read_csv(runs["local"] / SUBJECT_TARGETS[0])
    assert sorted(points["participant"].unique()) == ["P01", "P02"]
    assert set(points["condition"]) == {"S", "Pmid", "Ppeak"}
