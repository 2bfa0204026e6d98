"""Impedance coupling (LM-FBS, eq. 24 in its general form), the improved model and the full system."""
