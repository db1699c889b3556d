"""Validity checks: estimated irregular frequencies, consistency residuals, pre-flight warnings."""
