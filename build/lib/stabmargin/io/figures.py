"""Figures to files: SVG and PDF, atomically (``tables.staged``), with fixed metadata and SVG ids
so that reruns give identical files."""
from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path

from stabmargin.io.tables import staged

FORMATS = ("svg", "pdf")
# Without these, SVG ids and PDF dates change on every run and break reproducibility checks.
_METADATA = {"svg": {"Date": None}, "pdf": {"CreationDate": None, "ModDate": None}}


def save_figure(fig, base: str | os.PathLike, formats: Sequence[str] = FORMATS) -> dict:
    """Save ``fig`` as ``base.<fmt>`` for each format (temp file + rename); close it.

    Returns ``{"<name>_<fmt>": path}``.
    """
    import matplotlib
    import matplotlib.pyplot as plt

    base = Path(base)
    paths = {}
    with matplotlib.rc_context({"svg.hashsalt": "stabmargin"}):
        for fmt in formats:
            target = base.with_name(f"{base.name}.{fmt}")
            with staged(target) as tmp:
                fig.savefig(tmp, format=fmt, metadata=_METADATA.get(fmt))
            paths[f"{base.name}_{fmt}"] = target
    plt.close(fig)
    return paths
