"""Orchestration, no science: one trial (``trial``), one participant (``participant``: read,
process, write its tables) and the cohort tables (``aggregate``)."""
