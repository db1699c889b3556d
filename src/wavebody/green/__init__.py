"""Green functions: Rankine panel integrals and free-surface wave terms (numba kernels on arrays)."""
