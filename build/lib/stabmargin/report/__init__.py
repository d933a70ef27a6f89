"""The HTML report: methods text, provenance, every table, figure and recording of a run."""
