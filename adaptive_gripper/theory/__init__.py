"""Locating theory of the paper: support matrix (Section 2) and rigid jaw (Section 3.1)."""
