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
    if fsr.get("enabled") and lat.get("fsr_start_state") not in fsr.get("start_states", []):
        raise ValueError(f"invalid configuration:\n  lateral/fsr_start_state: "
                         f"{lat.get('fsr_start_state')!r} is not among fsr/start_states "
                         f"{fsr.get('start_states')}")
    return cfg


def load_config(path: str | Path) -> dict:
    """Read a YAML config file and validate it (defaults filled)."""
    text = Path(path).read_text()
    return validate_config(yaml.safe_load(text) or {})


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
