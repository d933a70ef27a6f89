"""Rerun recordings (.rrd): trials, participants and FSR solutions. Imported by no science package."""
