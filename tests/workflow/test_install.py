"""The package installs without the checkout: a wheel built from the checkout, installed into a
folder of its own (no editable link), runs its stages from another folder with the package data
it ships (the configuration schema, the report template)."""
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("install")
    wheel_dir, site = tmp / "wheel", tmp / "site"
    pip = [sys.executable, "-m", "pip", "--disable-pip-version-check", "-q"]
    # built from a copy: an in-tree build would leave build/ in the checkout
    source = tmp / "source"
    shutil.copytree(ROOT / "src", source / "src", ignore=shutil.ignore_patterns("__pycache__", "*.egg-info"))
    for name in ("pyproject.toml", "README.md"):
        shutil.copy(ROOT / name, source / name)
    # --no-deps: the dependencies are this venv's; the test is about the package's own files
    subprocess.run(pip + ["wheel", "--no-deps", "-w", str(wheel_dir), str(source)], check=True,
                   cwd=tmp)
    wheel = next(wheel_dir.glob("stabmargin-*.whl"))
    subprocess.run(pip + ["install", "--no-deps", "--target", str(site), str(wheel)], check=True)
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PYTHONPATH"] = str(site)
    away = tmp / "elsewhere"
    away.mkdir()
    return site, env, away


def _run(installed, *args):
    site, env, away = installed
    return subprocess.run([sys.executable, "-m", "stabmargin", *args], cwd=away, env=env,
                          capture_output=True, text=True)


def test_the_installed_copy_is_the_one_imported(installed):
    site, env, away = installed
    out = subprocess.run([sys.executable, "-c", "import stabmargin.config as c; print(c.__file__); "
                          "print(c.SCHEMA_PATH.is_file())"], cwd=away, env=env,
                         capture_output=True, text=True, check=True).stdout.split()
    assert Path(out[0]).is_relative_to(site), out
    assert out[1] == "True"  # the schema is package data


def test_a_stage_runs_outside_the_checkout(installed):
    c3d = ROOT / "tests" / "data" / "ktk-tennis"
    files = sorted(c3d.glob("*.c3d"))[:1]
    assert files, "fixture C3D missing"
    r = _run(installed, "inspect", *map(str, files))
    assert r.returncode == 0, r.stderr
    assert files[0].name in r.stdout
    r = _run(installed, "fsr", "tasks", "--config", str(ROOT / "config" / "ocp_model.yaml"))
    assert r.returncode == 0, r.stderr
    assert len(r.stdout.splitlines()) == 27


def test_a_missing_default_is_a_clear_error(installed):
    """Outside the checkout the model file has no default: the error says to pass it."""
    r = _run(installed, "fsr", "tasks")
    assert r.returncode == 1
    assert "pass the file explicitly" in r.stderr
