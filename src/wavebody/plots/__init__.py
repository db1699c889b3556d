"""Matplotlib figures of the results (imported lazily; matplotlib is an optional dependency)."""
