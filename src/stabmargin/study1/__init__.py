"""Study 1 (thesis chapter 4): CoM-model error metrics, repeated-measures ANOVAs, tables, figures."""
