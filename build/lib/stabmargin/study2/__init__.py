"""Study 2 (thesis chapter 6): the FSR stage's run (``fsr_run``), the adjusted lateral MoS,
mixed ANOVAs, tables and figures (``run``)."""
