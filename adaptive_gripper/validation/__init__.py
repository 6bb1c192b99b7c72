"""Checks of the simulation against the theory (sweeps, agreement figures)."""
