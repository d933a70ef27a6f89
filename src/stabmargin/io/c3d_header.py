"""What a C3D file holds, read from its header and parameter section only (no samples).

``validate`` checks every trial of a cohort against the marker set before any job runs, and
``inspect`` describes a file; neither needs the samples. ezc3d (1.7) has no option to skip the
data section, so the header and parameter blocks — the bytes before the data start block
announced in header word 9 — are copied to a temporary file that ezc3d reads as a file of zero
frames. The frame count and range come from the original header. Files for which ezc3d refuses
the cut copy (files written by ezc3d itself, such as the simulated cohort) are read whole.
"""
from __future__ import annotations

import shutil
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from stabmargin.io.c3d import C3DReadError, header_words
from stabmargin.io.c3d_events import C3DEvent, read_events
from stabmargin.io.labels import Channel, LabelError, LabelRules, resolve_channels, subject_lists


@dataclass
class C3DSummary:
    """Header and parameters of one C3D file.

    Attributes
    ----------
    path : the file.
    channels : POINT channels with their marker-set labels (``io.labels.Channel``).
    first_frame, last_frame : frame numbers of the header (1-based).
    rate_hz : POINT:RATE (Hz).
    units : POINT:UNITS as written.
    subjects : SUBJECTS:NAMES; ``label_prefixes`` SUBJECTS:LABEL_PREFIXES.
    events : the EVENT group's events (``io.c3d_events.C3DEvent``: label, context, time, frame),
        by time.
    force_plates : FORCE_PLATFORM:TYPE of each plate used.
    analog_channels, analog_rate_hz : ANALOG:USED and ANALOG:RATE (Hz; 0 without analogs).
    """

    path: Path
    channels: list[Channel]
    first_frame: int
    last_frame: int
    rate_hz: float
    units: str
    subjects: list[str] = field(default_factory=list)
    label_prefixes: list[str] = field(default_factory=list)
    events: list[C3DEvent] = field(default_factory=list)
    force_plates: list[int] = field(default_factory=list)
    analog_channels: int = 0
    analog_rate_hz: float = 0.0

    @property
    def labels(self) -> list[str]:
        """Marker-set labels of the channels, in file order."""
        return [c.label for c in self.channels]

    @property
    def n_frames(self) -> int:
        return self.last_frame - self.first_frame + 1


def _header_bytes(path: Path) -> bytes:
    """The header and parameter blocks (everything before the data start block)."""
    if path.stat().st_size < 512:
        raise C3DReadError(f"{path}: unreadable C3D (shorter than its 512-byte header)")
    words = header_words(path)
    data_start = words[8] if words else 0
    if data_start < 2:
        raise C3DReadError(f"{path}: unreadable C3D (data start block {data_start})")
    with open(path, "rb") as fh:
        return fh.read((data_start - 1) * 512)


def _strings(group, name: str) -> list[str]:
    if name not in group:
        return []
    value = group[name]["value"]
    return [str(v).strip() for v in (value if isinstance(value, (list, tuple)) else np.ravel(value))]


def _numbers(group, name: str) -> np.ndarray:
    return np.asarray(group[name]["value"], dtype=float) if name in group else np.zeros(0)


def read_c3d_summary(path: str | Path, rules: LabelRules | dict | None = None,
                     wanted: list[str] | None = None) -> C3DSummary:
    """Header, labels, subjects, events, force plates and analogs of a C3D file, without its
    samples.

    Parameters
    ----------
    path : the C3D file.
    rules : label rules (or the configuration's ``labels`` section), as for ``read_c3d``.
    wanted : marker-set labels that will be read (label clashes elsewhere are no error).

    Raises
    ------
    C3DReadError
        One line naming the file and the reason (unreadable file, label clash).
    """
    import ezc3d

    path = Path(path)
    rules = rules if isinstance(rules, LabelRules) else LabelRules.from_config(rules)
    if not path.is_file():
        raise C3DReadError(f"{path}: file not found")
    tmpdir = tempfile.mkdtemp(prefix="stabmargin-c3d-")
    try:
        head = Path(tmpdir) / "head.c3d"
        head.write_bytes(_header_bytes(path))
        try:
            c3d = ezc3d.c3d(str(head))
        except Exception:  # noqa: BLE001 — some writers' files (ezc3d's own among them) make
            c3d = ezc3d.c3d(str(path))  # ezc3d ask for a frame of the cut copy: read it all
        par, header = c3d["parameters"], c3d["header"]["points"]
        point = par["POINT"]
        labels = _strings(point, "LABELS")
        rate_hz = float(_numbers(point, "RATE").ravel()[0])
        units = (_strings(point, "UNITS") or [""])[0]
        first, last = int(header["first_frame"]) + 1, int(header["last_frame"]) + 1
        prefixes, names = subject_lists(par)
        events = read_events(par, rate_hz)
        plates = ([int(t) for t in _numbers(par["FORCE_PLATFORM"], "TYPE").ravel()]
                  if "FORCE_PLATFORM" in par else [])
        used = int(_numbers(par["FORCE_PLATFORM"], "USED").ravel()[0]) if plates else 0
        analog = par["ANALOG"] if "ANALOG" in par else {}
        n_analog = int(_numbers(analog, "USED").ravel()[0]) if "USED" in analog else 0
        analog_rate = float(_numbers(analog, "RATE").ravel()[0]) if n_analog else 0.0
    except C3DReadError:
        raise
    except Exception as exc:  # ezc3d raises OSError/RuntimeError/IndexError with C++ messages
        reason = str(exc).replace("\n", " ").strip() or type(exc).__name__
        raise C3DReadError(f"{path}: unreadable C3D ({reason})") from None
    finally:
        shutil.rmtree(tmpdir, ignore_errors=True)
    try:
        channels = resolve_channels(labels, prefixes, names, rules, wanted)
    except LabelError as exc:
        raise C3DReadError(f"{path}: {exc}") from None
    return C3DSummary(path, channels, first, last, rate_hz, units, names, prefixes, events,
                      plates[:used], n_analog, analog_rate)
