"""Block GMRES on all right-hand sides at once, for the dense boundary-element systems.

The systems of the solver are of the second kind (1/2 I + D, with the lid -I on its rows), whose
eigenvalues cluster near 1/2: unrestarted GMRES converges in a few tens of iterations for every
right-hand side, independently of the number of panels. The right-hand sides of one tolerance
form a block whose Krylov space is shared (block GMRES: each column's solution is sought in the
space built from all of them), which needs far fewer iterations than one Krylov space per column
when the right-hand sides are related: the diffraction problems at the many headings of Newman's
relation converge in 5 block iterations where one space each took 10-11 (the rotated barge, 2052
panels: 100 against 212 column products; its 7 load problems 98 against 131). Each iteration
costs one matrix product A @ V for the new Krylov vectors of every block still running (one
BLAS-3 product), their orthogonalisation against the block's basis and a small least-squares
problem; the whole solve costs about iterations x 8 N^2 m flops against 8/3 N^3 for the LU
factorisation: it wins at large N. The matrix is not overwritten and no factors are stored
(memory: the matrix plus m (iterations + 1) N for the Krylov bases).

Each block stops when every column's residual |b - A x| / |b| is below the block's tolerance
(the diagnostics' extra headings need fewer digits than the loads, so they form their own
block); a block whose new Krylov directions are (to within far less than its tolerance) already
in its space drops them, so that an easy column does not keep the block wide. A column that has
not converged within ``max_iter`` iterations is reported to the caller, which then falls back to
the direct LU solve (:func:`wavebody.bem.linear.factor_and_solve`), so a hard frequency is never
returned unconverged.

The block Arnoldi process uses classical Gram-Schmidt applied twice (as accurate as modified
Gram-Schmidt and done with matrix products) and a QR factorisation with column pivoting of each
new block; the residuals come from the least-squares problem of the block Hessenberg matrix
(Saad, Iterative Methods for Sparse Linear Systems, 2nd ed., 2003, sec. 6.12; Gutknecht, Block
Krylov space methods for linear systems with multiple right-hand sides, 2007).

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
import scipy.linalg

__all__ = ["gmres"]

#: a new Krylov direction whose norm after the orthogonalisation is below DROP x tolerance x |A v|
#: is dropped from its block (see :class:`_KrylovBlock`)
DROP = 1e-3


def gmres(matrix: np.ndarray, rhs: np.ndarray, *, tol: float | np.ndarray = 1e-10,
          max_iter: int = 100, shift: float = 0.0, predict: bool = False,
          budget: float | None = None) -> tuple[np.ndarray, np.ndarray, int]:
    """Solve ``(matrix + shift I) @ x = rhs`` by block GMRES, one block per tolerance.

    Parameters
    ----------
    matrix : (n, n) complex array
        The system matrix (not modified).
    rhs : (n, m) float or complex array
        Right-hand sides (real matrix and right-hand sides give a real solution).
    tol : float or (m,) array
        Relative residual |b - A x|_2 / |b|_2 at which each column stops.
    max_iter : int
        Largest number of block iterations.
    shift : float
        Added to the diagonal (the 1/2 of the second-kind equation) without forming the sum.
    predict : bool
        Stop early (from the 8th iteration on) when the geometric rate of the residuals so far
        predicts that the blocks still running will not reach their tolerances within the
        budget: the caller's direct solve then wastes little.
    budget : float, optional
        The work allowed, in column products (one column times the matrix: 8 N^2 flops); the
        blocks that have converged, and the directions a block has dropped, no longer count. By
        default ``max_iter`` times the number of columns. With ``predict``, GMRES gives up when
        the work done plus half the predicted remainder (GMRES usually speeds up as it goes)
        exceeds it.

    Returns
    -------
    x : (n, m) array
        The solution (zero for the columns that did not converge).
    converged : (m,) bool array
        Which columns reached their tolerance.
    iterations : int
        Iterations (block matrix products) performed.
    """
    from wavebody.bem.linear import blas_threads

    a = np.asarray(matrix)
    b = np.asarray(rhs, dtype=np.result_type(a.dtype, rhs.dtype, np.float64))
    n, m = b.shape
    tols = np.broadcast_to(np.asarray(tol, dtype=float), (m,)).copy()
    norms = np.linalg.norm(b, axis=0)
    x = np.zeros_like(b)
    converged = norms == 0.0
    running = np.flatnonzero(~converged)
    if running.size == 0:
        return x, converged, 0
    k = max(1, min(max_iter, n))
    groups = [_KrylovBlock(b, cols, tols[cols[0]], norms, k) for cols in _by_tolerance(running, tols)]
    allowed = float(k * running.size if budget is None else budget)
    spent = 0.0  # column products so far
    it = 0
    for it in range(k):
        live = [grp for grp in groups if not grp.done]
        blocks = [grp.current() for grp in live]
        sizes = [blk.shape[0] for blk in blocks]
        spent += sum(sizes)
        # one matrix product for the new Krylov vectors of every block still running
        w_all = np.concatenate(blocks) @ a.T
        if shift != 0.0:
            w_all += shift * np.concatenate(blocks)
        start = 0
        for grp, size in zip(live, sizes):
            # the block's small factorisations on one BLAS thread: several would spend more waking
            # up than working, and leave the next matrix product slower
            with blas_threads(1):
                grp.extend(w_all[start:start + size])
            start += size
            if grp.converged():
                x[:, grp.cols] = grp.solution()
                converged[grp.cols] = True
                grp.done = True
            elif grp.size == 0:  # an invariant Krylov space without the tolerance: singular there
                grp.done = True
        live = [grp for grp in groups if not grp.done]
        if not live:
            break
        if predict and it >= 7:
            # iterations each running column needs at its geometric rate so far; GMRES usually
            # speeds up as it goes (superlinear convergence): half the predicted remainder counts
            remainder = 0.0
            worst = 0.0
            for grp in live:
                rate = grp.residuals ** (1.0 / (it + 1))
                with np.errstate(divide="ignore", invalid="ignore"):
                    needed = np.where(rate < 1.0, np.log(grp.tol) / np.log(rate), np.inf)
                worst = max(worst, float(np.max(needed)))
                remainder += grp.size * max(float(np.max(needed)) - (it + 1), 0.0)
            if worst > 2 * k or spent + 0.5 * remainder > allowed:
                break
    return x, converged, it + 1


def _by_tolerance(columns: np.ndarray, tols: np.ndarray) -> list[np.ndarray]:
    """The columns grouped by equal tolerance (each group one block), in their order."""
    return [columns[tols[columns] == t] for t in np.unique(tols[columns])]


class _KrylovBlock:
    """The block Krylov space of one group of columns and its least-squares solution.

    The basis vectors are the rows of ``vecs`` (iteration-major: the memory touched is the
    vectors made so far); the block Arnoldi relation A V_j = V_{j+1} H_j is kept in ``hess``.
    Each new block is orthonormalised by a QR factorisation with column pivoting, and the
    directions whose norm after the orthogonalisation is below ``DROP`` times the tolerance
    (relative to |A v|) are dropped: the Krylov space is invariant there to within far less than
    the tolerance (an eigenvector, or two columns that share their directions), so the block
    shrinks instead of multiplying noise.
    """

    def __init__(self, b: np.ndarray, cols: np.ndarray, tol: float, norms: np.ndarray, k: int):
        self.cols, self.tol, self.norms = cols, float(tol), norms[cols]
        self.done = False
        m = cols.size
        n = b.shape[0]
        # np.empty: only the part written is ever read (and touched: calloc'd zeros may be
        # memset when the allocator serves them from its heap)
        self.vecs = np.empty(((k + 1) * m, n), dtype=b.dtype)
        self.hess = np.empty(((k + 1) * m, k * m), dtype=b.dtype)
        # each column scaled to unit norm first: a direction is dropped only if it is negligible in
        # every column against that column's own norm
        q, r = self._orthonormal(b[:, cols].T / self.norms[:, None], 1.0)
        self.r0 = r * self.norms  # b = V_0^T r0
        self.rows = q.shape[0]  # basis vectors so far
        self.used = 0  # of them, multiplied by the matrix (the columns of hess)
        self.vecs[: self.rows] = q
        self.size = q.shape[0]
        self.residuals = np.ones(m)
        self.y = None

    def _orthonormal(self, w: np.ndarray, scale: float) -> tuple[np.ndarray, np.ndarray]:
        """Rows q (t, n) orthonormal and r (t, p) with w = r^T q to within the dropped part: a QR
        factorisation of w^T, then the SVD of its small triangle (rank revealing), the singular
        directions below ``DROP`` x tolerance x ``scale`` dropped."""
        # w^T is Fortran-ordered (w C-ordered): LAPACK works on it in place
        q, r = scipy.linalg.qr(w.T, mode="economic", overwrite_a=True, check_finite=False)
        u, sv, vh = np.linalg.svd(r)
        keep = int(np.count_nonzero(sv > DROP * self.tol * scale))
        return np.ascontiguousarray((q @ u[:, :keep]).T), sv[:keep, None] * vh[:keep]

    def current(self) -> np.ndarray:
        """The newest basis vectors (size, n), to multiply by the matrix."""
        return self.vecs[self.rows - self.size: self.rows]

    def extend(self, w: np.ndarray) -> None:
        """Add the product ``w`` = A @ current() to the basis and update the residuals."""
        scale = float(np.linalg.norm(w, axis=1).max())
        c0, p = self.used, self.size
        v = self.vecs[: self.rows]
        h_new = np.zeros((self.rows, p), dtype=w.dtype)
        for _ in range(2):  # classical Gram-Schmidt, twice (matrix products)
            h = (v @ w.conj().T).conj()  # h[i, c] = <v_i, w_c>
            w = w - h.T @ v
            h_new += h
        q, r = self._orthonormal(w, max(scale, 1e-300))
        t = q.shape[0]
        self.hess[: self.rows, c0:c0 + p] = h_new
        self.hess[self.rows:self.rows + t, :c0] = 0.0  # block upper Hessenberg
        self.hess[self.rows:self.rows + t, c0:c0 + p] = r
        self.vecs[self.rows:self.rows + t] = q
        self.used += p
        self.rows += t
        self.size = t
        # least squares min |E_1 r0 - H y| for every column at once
        h_bar = self.hess[: self.rows, : self.used]
        g = np.zeros((self.rows, self.cols.size), dtype=h_bar.dtype)
        g[: self.r0.shape[0]] = self.r0
        # by a QR factorisation (h_bar has full column rank: its subdiagonal blocks are the
        # triangles of the kept directions)
        q, r = scipy.linalg.qr(h_bar, mode="economic", check_finite=False)
        self.y = scipy.linalg.solve_triangular(r, q.conj().T @ g, check_finite=False)
        self.residuals = np.linalg.norm(g - h_bar @ self.y, axis=0) / self.norms

    def converged(self) -> bool:
        return bool(np.all(self.residuals <= self.tol))

    def solution(self) -> np.ndarray:
        """x (n, m) of the columns from the last least-squares solution."""
        return self.vecs[: self.used].T @ self.y
