"""Segment models from YAML: segments, mass fractions and model variants (renormalised).

Keys of a segment-model file: ``name``, ``source``, ``segments`` (each: ``proximal`` and
``distal`` landmark, ``mass_fraction`` of body mass, ``com_fraction`` of the way from proximal
to distal; proximal = distal with ``com_fraction`` 0 puts the segment's mass at that point),
``variants`` (each: ``description``, ``segments``), ``reference_model`` (default: the first
variant) and ``extends`` (optional: a segment-model file, relative to this one, whose segments
and variants this file keeps and adds to; its own entries win on a name clash).
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import yaml


@dataclass(frozen=True)
class Segment:
    name: str
    proximal: str
    distal: str
    mass_fraction: float
    com_fraction: float


@dataclass
class SegmentModel:
    """A set of segments and named variants (subsets of them with renormalised masses)."""

    name: str
    segments: dict[str, Segment]
    variants: dict[str, list[str]]
    reference: str
    source: str = ""

    @classmethod
    def from_yaml(cls, path: str | Path) -> "SegmentModel":
        path = Path(path)
        spec = yaml.safe_load(path.read_text())
        segments = {name: Segment(name=name, **s) for name, s in spec["segments"].items()}
        variants = {name: list(v["segments"]) for name, v in spec["variants"].items()}
        reference = spec.get("reference_model")
        source = spec.get("source", "")
        if "extends" in spec:
            base = cls.from_yaml(path.parent / spec["extends"])
            segments = {**base.segments, **segments}
            variants = {**base.variants, **variants}
            reference = reference or base.reference
            source = f"{source} Extends {base.name}: {base.source}".strip()
        model = cls(name=spec["name"], segments=segments, variants=variants,
                    reference=reference or next(iter(variants)), source=source)
        model.validate(path)
        return model

    def validate(self, origin="segment model") -> None:
        for variant, names in self.variants.items():
            unknown = [n for n in names if n not in self.segments]
            if unknown:
                raise ValueError(f"{origin}: variant '{variant}' names unknown segments {unknown}")
            if not names:
                raise ValueError(f"{origin}: variant '{variant}' has no segments")
        if self.reference not in self.variants:
            raise ValueError(f"{origin}: reference model '{self.reference}' is not a variant")
        for s in self.segments.values():
            if s.mass_fraction <= 0 or not 0 <= s.com_fraction <= 1.5:
                raise ValueError(f"{origin}: segment '{s.name}' has an implausible mass or CoM fraction")

    def mass_fractions(self, variant: str) -> dict[str, float]:
        """Mass fractions of a variant's segments, renormalised to sum to 1."""
        names = self.variants[variant]
        total = sum(self.segments[n].mass_fraction for n in names)
        return {n: self.segments[n].mass_fraction / total for n in names}

    def landmarks(self) -> set[str]:
        return {p for s in self.segments.values() for p in (s.proximal, s.distal)}
