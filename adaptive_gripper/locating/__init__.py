"""Locating state of the part: supports from contacts (observer) and the stages (stage machine)."""
