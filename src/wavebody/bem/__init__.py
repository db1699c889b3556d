"""Boundary-element solver: assembly, linear solve, force integration (plain arrays only)."""
