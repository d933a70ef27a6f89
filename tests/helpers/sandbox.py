"""A runnable copy of the workflow in another folder, for tests and benchmarks."""
from __future__ import annotations

import os
import shutil
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
PARTS = ("Snakefile", "workflow", "config", "data/real")


def copy_workflow(dest: str | Path, root: str | Path = ROOT) -> Path:
    """Copy the Snakefile, workflow/, config/ and the example data into ``dest``."""
    dest, root = Path(dest), Path(root)
    for part in PARTS:
        src, dst = root / part, dest / part
        if src.is_dir():
            shutil.copytree(src, dst)
        else:
            dst.parent.mkdir(parents=True, exist_ok=True)
            shutil.copy(src, dst)
    return dest


def workflow_env(root: str | Path = ROOT) -> dict:
    """Environment in which a copy's jobs run this checkout's code with this interpreter's tools
    (``python -m stabmargin`` and ``snakemake`` from the same venv; SLURM jobs inherit it)."""
    bin_dir = Path(sys.executable).parent
    return {**os.environ, "PATH": f"{bin_dir}{os.pathsep}{os.environ.get('PATH', '')}",
            "PYTHONPATH": os.pathsep.join(filter(None, [str(Path(root) / "src"),
                                                         os.environ.get("PYTHONPATH")]))}
