"""Workflow configuration: loading, schema validation and defaults (one schema for CLI and Snakemake)."""
from __future__ import annotations

import copy
import hashlib
import json
from pathlib import Path

import jsonschema
import yaml

# package data: found wherever the package is installed
SCHEMA_PATH = Path(__file__).resolve().parent / "schemas" / "config.schema.yaml"
CHECKOUT = Path(__file__).resolve().parents[2]


def checkout_file(relative: str) -> Path:
    """A default input file of the repository (``config/...``): the workflow's data files live
    in the checkout, not in the installed package, so an installed package run outside the
    checkout must be given the file explicitly."""
    path = CHECKOUT / relative
    if not path.is_file():
        raise FileNotFoundError(f"{relative}: no default outside the stabmargin checkout "
                                f"(looked in {CHECKOUT}); pass the file explicitly")
    return path


def _with_defaults(validator_class):
    validate_properties = validator_class.VALIDATORS["properties"]

    def set_defaults(validator, properties, instance, schema):
        if isinstance(instance, dict):
            for name, sub in properties.items():
                if "default" in sub and name not in instance:
                    instance[name] = copy.deepcopy(sub["default"])
        yield from validate_properties(validator, properties, instance, schema)

    return jsonschema.validators.extend(validator_class, {"properties": set_defaults})


DefaultFillingValidator = _with_defaults(jsonschema.Draft202012Validator)
#: top-level sections of the configuration
_SECTIONS = frozenset(yaml.safe_load(SCHEMA_PATH.read_text())["properties"])


def schema_defaults(section: str, schema_path: str | Path = SCHEMA_PATH) -> dict:
    """The defaults of one top-level section of the schema (e.g. ``"statistics"``)."""
    schema = yaml.safe_load(Path(schema_path).read_text())
    out: dict = {}
    validator = DefaultFillingValidator(schema["properties"][section])
    for _ in range(3):  # nested objects are filled once they exist
        list(validator.iter_errors(out))
    return out


def validate_config(cfg: dict, schema_path: str | Path = SCHEMA_PATH) -> dict:
    """Validate ``cfg`` against the schema, filling every default; returns a new dict.

    Raises ValueError listing every violation with its key path.
    """
    schema = yaml.safe_load(Path(schema_path).read_text())
    cfg = copy.deepcopy(cfg or {})
    validator = DefaultFillingValidator(schema)
    # Defaults of nested objects are filled only once the object exists: iterate to a fixed point.
    for _ in range(3):
        errors = sorted(validator.iter_errors(cfg), key=lambda e: list(e.path))
    if errors:
        lines = [f"  {'/'.join(map(str, e.path)) or '(top)'}: {e.message}" for e in errors]
        raise ValueError("invalid configuration:\n" + "\n".join(lines))
    low, high = cfg.get("stability", {}).get("onset_fit_fractions", [0.0, 1.0])
    if not low < high:
        raise ValueError(f"invalid configuration:\n  stability/onset_fit_fractions: {[low, high]} "
                         "must rise (the fit runs from the first fraction of the peak speed to "
                         "the second)")
    fsr, lat = cfg.get("fsr", {}), cfg.get("lateral", {})
    used = lat.get("fsr_start_state")
    # the lateral analysis reads its rule's FSR, surface (ξ(t)) and subject-specific FSRs
    for where, section in (("fsr", fsr), ("fsr/surface", fsr.get("surface", {})),
                           ("fsr/subject_specific", fsr.get("subject_specific", {}))):
        if fsr.get("enabled") and section.get("enabled", True) \
                and used not in section.get("start_states", []):
            raise ValueError(f"invalid configuration:\n  lateral/fsr_start_state: {used!r} is not "
                             f"among {where}/start_states {section.get('start_states')}")
    return cfg


def load_config(path: str | Path) -> dict:
    """Read a YAML config file and validate it (defaults filled).

    A stage's slice (written by :func:`stage_slice`) comes back as a :class:`StageConfig`: the
    sections outside the slice are withheld, and reading one is an error.
    """
    raw = yaml.safe_load(Path(path).read_text()) or {}
    stage = raw.pop(STAGE_KEY, None) if isinstance(raw, dict) else None
    cfg = validate_config(raw)
    return StageConfig(cfg, stage) if stage else cfg


#: The configuration sections each workflow stage reads. The workflow hands a stage only its
#: slice, so that a change elsewhere (e.g. ``lateral.*``) does not rerun it; a stage that reads a
#: section outside its slice fails (:class:`StageConfig`), so this table cannot silently drift.
STAGE_SECTIONS = {
    "process": ("dataset", "markerset", "segment_model", "axis_map", "labels", "preprocessing",
                "stability", "force_plates"),
    "record": ("dataset", "segment_model", "results_dir"),
    "statistics": ("statistics", "segment_model", "results_dir"),
    "lateral": ("lateral", "statistics", "segment_model", "results_dir"),
    "fsr_bodies": ("dataset", "lateral", "segment_model", "results_dir"),
}
STAGE_KEY = "_stage"


def stage_slice(cfg: dict, stage: str) -> dict:
    """The part of a validated configuration that ``stage`` reads (``STAGE_SECTIONS``), marked
    with its stage so that :func:`load_config` withholds the rest."""
    if stage not in STAGE_SECTIONS:
        raise ValueError(f"unknown stage {stage!r}; expected one of {sorted(STAGE_SECTIONS)}")
    return {STAGE_KEY: stage, **{k: copy.deepcopy(cfg[k]) for k in STAGE_SECTIONS[stage]}}


class StageConfig(dict):
    """A stage's configuration: its sections, defaults filled; the others raise KeyError."""

    def __init__(self, cfg: dict | None = None, stage: str | None = None):
        allowed = STAGE_SECTIONS.get(stage, ())
        super().__init__({k: v for k, v in (cfg or {}).items() if k in allowed})
        self.stage = stage

    def _check(self, key):
        if key not in STAGE_SECTIONS.get(self.stage, ()) and key in _SECTIONS:
            raise KeyError(f"configuration section '{key}' is not in the slice of stage "
                           f"'{self.stage}' (stabmargin.config.STAGE_SECTIONS)")

    def __getitem__(self, key):
        self._check(key)
        return super().__getitem__(key)

    def get(self, key, default=None):
        self._check(key)
        return super().get(key, default)

    def __contains__(self, key):
        self._check(key)
        return super().__contains__(key)

    def __reduce__(self):  # copy/deepcopy/pickle keep the stage
        return (StageConfig, (dict(self), self.stage))


def config_hash(cfg: dict) -> str:
    """Short SHA-256 of the canonical JSON of a configuration, for provenance."""
    return hashlib.sha256(json.dumps(cfg, sort_keys=True, default=str).encode()).hexdigest()[:12]


def participant_ids(cfg: dict) -> list[str]:
    """The participants to process: configured, simulated (P01..Pnn), or read from the sheet."""
    ids = cfg["dataset"].get("participant_ids") or []
    if ids:
        return list(ids)
    if cfg["dataset"]["simulated"]:
        return [f"P{i:02d}" for i in range(1, cfg["cohort"]["n_participants"] + 1)]
    import pandas as pd

    sheet = pd.read_csv(cfg["dataset"]["participants"], sep="\t", dtype=str, keep_default_na=False)
    return list(sheet["participant"])


PACKAGE_DIR = Path(__file__).resolve().parent
#: The package's modules every workflow stage runs (CLI, configuration, I/O, science).
BASE_CODE = ("__init__.py", "__main__.py", "cli.py", "config.py", "schemas", "markers.py", "io",
             "kinematics", "stability", "stats")


def code_version(*parts: str, package_dir: str | Path = PACKAGE_DIR) -> str:
    """SHA-256 (12 hex) of the source of ``BASE_CODE`` plus ``parts`` (subpackages or modules of
    the package, e.g. ``"pipeline"``, ``"viz"``) — of the package that is imported, i.e. the one
    the jobs run. The workflow gives it to each rule as a param, so that a change of the code a
    stage runs reruns that stage, and a change of another stage's code does not."""
    root = Path(package_dir)
    digest = hashlib.sha256()
    for part in (*BASE_CODE, *parts):
        path = root / part
        if not path.exists():
            raise FileNotFoundError(f"{path}: not part of the package")
        for f in (sorted(path.rglob("*")) if path.is_dir() else [path]):
            if f.is_file() and f.suffix in (".py", ".yaml", ".j2"):
                digest.update(f.relative_to(root).as_posix().encode() + b"\0" + f.read_bytes())
    return digest.hexdigest()[:12]
