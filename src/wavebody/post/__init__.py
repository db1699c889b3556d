"""Post-processing of the panel potentials: Kochin functions and far-field quantities."""
