"""GMRES on all right-hand sides at once, for the dense boundary-element systems.

The systems of the solver are of the second kind (1/2 I + D, with the lid -I on its rows), whose
eigenvalues cluster near 1/2: unrestarted GMRES converges in a few tens of iterations for every
right-hand side, independently of the number of panels. Each iteration of :func:`gmres` costs
one matrix product A @ V (N x N by N x m, a BLAS-3 product for the m right-hand sides still
running) plus the orthogonalisation of each column's Krylov vector against its own basis, so the
whole solve costs about iterations x 8 N^2 m flops against 8/3 N^3 for the LU factorisation:
it wins when iterations x m < N / 3, at large N. The matrix is not overwritten and no factors
are stored (memory: the matrix plus m (iterations + 1) N for the Krylov bases).

Each column stops when its residual |b - A x| / |b| is below its tolerance (given per column:
the diagnostics' extra headings need fewer digits than the loads); a column that has not
converged within ``max_iter`` iterations is reported to the caller, which then falls back to the
direct LU solve (:func:`wavebody.bem.linear.factor_and_solve`), so a hard frequency is never
returned unconverged.

The Arnoldi process uses classical Gram-Schmidt applied twice (as accurate as modified
Gram-Schmidt and done with matrix products), and the residual norm of every column is tracked by
Givens rotations of its Hessenberg matrix (Saad & Schultz 1986; Saad, Iterative Methods for
Sparse Linear Systems, 2nd ed., 2003, sec. 6.5).

Example
-------
>>> import numpy as np
>>> from wavebody.bem.iterative import gmres
>>> rng = np.random.default_rng(0)
>>> a = 0.5 * np.eye(50) + 0.02 * rng.standard_normal((50, 50))
>>> b = rng.standard_normal((50, 3)) + 0j
>>> x, ok, iters = gmres(a, b, tol=1e-12)
>>> bool(ok.all()), bool(np.abs(a @ x - b).max() < 1e-10)
(True, True)
"""

from __future__ import annotations

import numpy as np

__all__ = ["gmres"]


def gmres(matrix: np.ndarray, rhs: np.ndarray, *, tol: float | np.ndarray = 1e-10,
          max_iter: int = 100, shift: float = 0.0) -> tuple[np.ndarray, np.ndarray, int]:
    """Solve ``(matrix + shift I) @ x = rhs`` column by column with unrestarted GMRES, all columns
    together.

    Parameters
    ----------
    matrix : (n, n) complex array
        The system matrix (not modified).
    shift : float
        Added to the diagonal (the 1/2 of the second-kind equation) without forming the sum.
    rhs : (n, m) float or complex array
        Right-hand sides (real matrix and right-hand sides give a real solution).
    tol : float or (m,) array
        Relative residual |b - A x|_2 / |b|_2 at which each column stops.
    max_iter : int
        Largest Krylov dimension per column.

    Returns
    -------
    x : (n, m) complex array
        The solution (for unconverged columns, the best iterate reached).
    converged : (m,) bool array
        Which columns reached their tolerance.
    iterations : int
        Iterations (matrix products) performed.
    """
    a = np.asarray(matrix)
    b = np.asarray(rhs, dtype=np.result_type(a.dtype, rhs.dtype, np.float64))
    n, m = b.shape
    tols = np.broadcast_to(np.asarray(tol, dtype=float), (m,)).copy()
    norms = np.linalg.norm(b, axis=0)
    x = np.zeros_like(b)
    converged = norms == 0.0
    run = np.flatnonzero(~converged)
    if run.size == 0:
        return x, converged, 0
    k = min(max_iter, n)
    basis = np.zeros((m, k + 1, n), dtype=b.dtype)  # basis[c, j] = Krylov vector j of column c
    hess = np.zeros((m, k + 1, k), dtype=b.dtype)
    cs = np.zeros((m, k), dtype=b.dtype)
    sn = np.zeros((m, k), dtype=b.dtype)
    g = np.zeros((m, k + 1), dtype=b.dtype)
    basis[run, 0] = (b[:, run] / norms[run]).T
    g[run, 0] = norms[run]
    size = np.zeros(m, dtype=int)  # Krylov dimension reached by each column
    active = run
    it = 0
    for it in range(k):
        v_it = basis[active, it]  # (n_active, n)
        w = (a @ v_it.T).T
        if shift != 0.0:
            w += shift * v_it
        for _ in range(2):  # classical Gram-Schmidt, twice
            v = basis[active, : it + 1]  # (n_active, it + 1, n)
            h = np.einsum("cjn,cn->cj", v.conj(), w)
            w -= np.einsum("cjn,cj->cn", v, h)
            hess[active, : it + 1, it] += h
        beta = np.linalg.norm(w, axis=1)
        hess[active, it + 1, it] = beta
        safe = np.where(beta > 0.0, beta, 1.0)
        basis[active, it + 1] = w / safe[:, None]
        # Givens rotations: apply the previous ones to the new column, then eliminate h[it + 1, it]
        col = hess[active, : it + 2, it]
        for j in range(it):
            c, s = cs[active, j], sn[active, j]
            top = c * col[:, j] + s * col[:, j + 1]
            col[:, j + 1] = -np.conj(s) * col[:, j] + np.conj(c) * col[:, j + 1]
            col[:, j] = top
        r = np.sqrt(np.abs(col[:, it]) ** 2 + np.abs(col[:, it + 1]) ** 2)
        r_safe = np.where(r > 0.0, r, 1.0)
        c = col[:, it] / r_safe
        s = col[:, it + 1] / r_safe
        c = np.where(r > 0.0, np.conj(c), 1.0)
        s = np.where(r > 0.0, np.conj(s), 0.0)
        cs[active, it], sn[active, it] = c, s
        col[:, it] = r
        col[:, it + 1] = 0.0
        hess[active, : it + 2, it] = col
        g_next = -np.conj(s) * g[active, it]
        g[active, it] = c * g[active, it]
        g[active, it + 1] = g_next
        size[active] = it + 1
        resid = np.abs(g_next) / norms[active]
        reached = resid <= tols[active]
        converged[active[reached]] = True
        # an invariant Krylov space (beta = 0) without the tolerance: the matrix is singular there
        stop = reached | (beta == 0.0)
        if stop.all():
            active = active[:0]
            break
        active = active[~stop]
    # back-substitution of the triangular systems, column by column (sizes differ)
    for c in run:
        j = size[c]
        if j == 0:
            continue
        y = _upper_solve(hess[c, :j, :j], g[c, :j])
        x[:, c] = basis[c, :j].T @ y
    return x, converged, it + 1


def _upper_solve(r: np.ndarray, rhs: np.ndarray) -> np.ndarray:
    """Solve the upper-triangular system r y = rhs (the rotated Hessenberg matrix)."""
    from scipy.linalg import solve_triangular

    return solve_triangular(r, rhs, lower=False, check_finite=False)
