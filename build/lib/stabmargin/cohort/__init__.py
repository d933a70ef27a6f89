"""Simulated cohort of balance-recovery trials on a moving platform (SIMULATED DATA).

Motion comes from controller-driven planar multi-body models under the exact platform
waveforms (``dynamics``: sagittal ankle/hip double pendulum with delayed feedback; frontal
four-link model with lift-off, counterbalance and a reactive crossover step decided from the
simulated extrapolated CoM; ``arms``: second-order arm responses), mapped onto a 3-D 13-segment
skeleton scaled with Winter's proportions (``skeleton``) that carries the thesis-like marker set,
then degraded by noise, soft-tissue wobble and occlusions (``artefacts``) and written as C3D with
ground truth (``generate``). Entry points: ``generate.generate`` and the ``cohort`` CLI command.
"""
