"""Direct-collocation feasible stability regions (Inkol 2018, Study 2)."""
