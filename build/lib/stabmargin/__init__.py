"""stabmargin — dynamic stability margins from motion capture (after Inkol 2018)."""

__version__ = "0.1.0"
