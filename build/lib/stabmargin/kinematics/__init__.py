"""Markers to centres of mass (thesis chapter 3): gap filling and the 6 Hz Butterworth filter,
landmarks from marker sets, segment models and the whole-body CoM of each anthropometric variant."""
