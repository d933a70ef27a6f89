"""Atomic file writing: a reader (or Snakemake) never sees a half-written output, and a failure
leaves no partial file behind."""
from __future__ import annotations

import glob
import json
import os
import re
import tempfile
from collections.abc import Callable
from contextlib import contextmanager
from pathlib import Path

import pandas as pd


def project_relative(path: str | os.PathLike) -> str:
    """``path`` relative to the working directory (the project folder of a run) when it lies
    inside it, else as given: tables then read the same from whatever folder the run was in."""
    rel = os.path.relpath(Path(path).resolve(), Path.cwd().resolve())
    return str(path) if rel.startswith("..") else rel


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _publish(tmp: str | os.PathLike, path: Path) -> None:
    """Rename ``tmp`` onto ``path`` with the permissions a plain ``open`` would give (mkstemp
    creates 0600 files)."""
    os.chmod(tmp, 0o666 & ~_umask())
    os.replace(tmp, path)


def _temporary(path: Path) -> str:
    """A new temporary file beside ``path``; temporaries of ``path`` left by a killed writer
    (kill -9 leaves no chance to clean up) are removed first: each output has one writer."""
    path.parent.mkdir(parents=True, exist_ok=True)
    for stray in path.parent.glob(f".{glob.escape(path.stem)}.*{glob.escape(path.suffix)}"):
        if re.fullmatch(rf"\.{re.escape(path.stem)}\.[A-Za-z0-9_]{{8}}{re.escape(path.suffix)}",
                        stray.name):
            stray.unlink(missing_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.stem}.", suffix=path.suffix)
    os.close(fd)
    return tmp


@contextmanager
def staged(path: str | os.PathLike):
    """Yield a temporary path beside ``path`` (same suffix); rename it onto ``path`` on success."""
    path = Path(path)
    tmp = _temporary(path)
    try:
        yield Path(tmp)
        _publish(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def write_text_atomic(text: str, path: str | os.PathLike) -> Path:
    with staged(path) as tmp:
        tmp.write_text(text, encoding="utf-8")
    return Path(path)


def write_csv_atomic(df: pd.DataFrame, path: str | os.PathLike, **kwargs) -> Path:
    return write_text_atomic(df.to_csv(index=False, **kwargs), path)


def write_json_atomic(obj, path: str | os.PathLike) -> Path:
    return write_text_atomic(json.dumps(obj, indent=2, default=str) + "\n", path)


def write_all_or_nothing(writers: dict[Path, Callable[[Path], None]]) -> None:
    """Run each ``writer(tmp_path)``; rename every file only once all of them succeeded."""
    tmps: list[tuple[Path, Path]] = []
    try:
        for path, writer in writers.items():
            path = Path(path)
            tmp = _temporary(path)
            tmps.append((Path(tmp), path))
            writer(Path(tmp))
    except BaseException:
        for tmp, _ in tmps:
            tmp.unlink(missing_ok=True)
        raise
    for tmp, path in tmps:
        _publish(tmp, path)
