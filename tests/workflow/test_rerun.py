"""Reruns of the reduced main job (issue 16): a run killed with SIGKILL mid-way, in another
folder, resumed the way `make run` resumes (the killed run's lock released, incomplete jobs
redone), ends with every result table, LaTeX file, figure and recording equal to an uninterrupted
run's -- so the outputs depend neither on the folder nor on the interruption."""
import os
import signal
import subprocess
import time
from pathlib import Path

import pytest

from helpers.sandbox import copy_workflow

from .conftest import BIN, ENV, snakemake

ARGS = ("--cores", "2", "--configfile", "config/config.yaml", "config/config.ci.yaml")
# differ by design: wall times (the batches and *_timing.csv: kept out of the result tables), the
# report's generation time, logs
VOLATILE = ("logs/", "reports/index.html", "_timing.csv", "fsr/batches/", "fsr/surface/",
            "fsr/subjects/batches/")


def outputs(workdir: Path) -> dict[str, Path]:
    base = workdir / "results" / "ci"
    return {str(p.relative_to(base)): p for p in base.rglob("*")
            if p.is_file() and not any(v in str(p.relative_to(base)) for v in VOLATILE)}


def differences(a: Path, b: Path) -> list[str]:
    left, right = outputs(a), outputs(b)
    out = [f"only in one run: {name}" for name in sorted(set(left) ^ set(right))]
    for name in sorted(set(left) & set(right)):
        if left[name].read_bytes() == right[name].read_bytes():
            continue
        if name.endswith(".rrd"):
            # recording ids, log times and the chunking (rerun batches rows on a timer, so a
            # loaded machine splits them differently) vary; the data must not
            r = subprocess.run([str(BIN / "rerun"), "rrd", "compare", "--unordered",
                                str(left[name]), str(right[name])], capture_output=True, text=True)
            if r.returncode == 0:
                continue
        out.append(f"differs: {name}")
    return out


@pytest.fixture(scope="module")
def uninterrupted(tmp_path_factory):
    workdir = tmp_path_factory.mktemp("uninterrupted")
    copy_workflow(workdir)
    snakemake(workdir, *ARGS)
    return workdir


def test_a_run_killed_mid_way_resumes_to_the_outputs_of_an_uninterrupted_one(uninterrupted,
                                                                             tmp_path):
    copy_workflow(tmp_path)
    profile = ("--workflow-profile", "workflow/profiles/default")
    job = subprocess.Popen([str(BIN / "snakemake"), *profile, *ARGS], cwd=tmp_path, env=ENV,
                           stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                           start_new_session=True)
    # kill once the per-participant jobs are under way (the cohort exists, outputs are partial)
    deadline = time.monotonic() + 600
    while not list((tmp_path / "results/ci/study1/participants").glob("*/outcomes.parquet")):
        assert job.poll() is None, "the run ended before it could be killed"
        assert time.monotonic() < deadline
        time.sleep(0.5)
    os.killpg(job.pid, signal.SIGKILL)
    job.wait()
    assert not (tmp_path / "results/ci/reports/index.html").exists()
    # what `make run` does: release the killed run's lock, then run with the profile
    snakemake(tmp_path, *profile, *ARGS, "--unlock")
    snakemake(tmp_path, *profile, *ARGS)
    assert differences(uninterrupted, tmp_path) == []
    # no temporary of a killed writer is left (Snakemake's own directory markers are expected)
    strays = [p for p in (tmp_path / "results").rglob(".*")
              if p.is_file() and p.name != ".snakemake_timestamp"]
    assert strays == [], strays
