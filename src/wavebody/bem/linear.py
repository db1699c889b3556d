"""Dense linear solve: factor once per frequency, solve every right-hand side in one call."""

from __future__ import annotations

import numpy as np
import scipy.linalg

from wavebody.errors import SolverError


def factor_and_solve(matrix: np.ndarray, rhs: np.ndarray, *, label: str = "") -> np.ndarray:
    """Solve ``matrix @ x = rhs`` for all columns of ``rhs`` with one LU factorisation.

    Raises
    ------
    SolverError
        If the matrix is singular to working precision or holds non-finite entries.
    """
    if not np.all(np.isfinite(matrix)):
        raise SolverError(f"{label}: the influence matrix has non-finite entries")
    try:
        lu, piv = scipy.linalg.lu_factor(matrix, overwrite_a=True, check_finite=False)
    except (np.linalg.LinAlgError, ValueError) as exc:  # pragma: no cover - LAPACK failure
        raise SolverError(f"{label}: LU factorisation failed ({exc})") from exc
    d = np.abs(np.diag(lu))
    if d.min() <= 1e-14 * d.max():
        raise SolverError(f"{label}: the boundary-element system is singular (pivot ratio {d.min() / d.max():.1e})")
    return scipy.linalg.lu_solve((lu, piv), rhs, check_finite=False)
