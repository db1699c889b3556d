"""A complex influence matrix held as its dense real part and a low-rank imaginary part.

The imaginary part of the free-surface Green function is that of the propagating wave alone, a
smooth function of rank M (:mod:`wavebody.green.propagating`), so the boundary-element matrices
are A = R + i P Q^T with R real (m, n) and P (m, M), Q (n, M) real, M a few tens. Held so, the
matrix takes half the memory of the complex array, and a product with c complex columns costs a
real product with 2c columns (half the flops and half the memory traffic of the complex one) plus
O((m + n) M c): what GMRES repeats at every iteration.

Example
-------
>>> import numpy as np
>>> from wavebody.bem.split_matrix import SplitMatrix
>>> rng = np.random.default_rng(1)
>>> a = SplitMatrix(rng.standard_normal((5, 5)), rng.standard_normal((5, 2)), rng.standard_normal((5, 2)))
>>> v = rng.standard_normal((5, 3)) + 1j * rng.standard_normal((5, 3))
>>> bool(np.allclose(a @ v, a.dense() @ v)), bool(np.allclose(a.rows_times_transpose(v.T), v.T @ a.dense().T))
(True, True)
"""

from __future__ import annotations

import numpy as np

__all__ = ["SplitMatrix"]


class SplitMatrix:
    """A = ``real`` + i (``rows`` @ ``cols``.T + ``sparse``), a complex (m, n) matrix.

    Parameters
    ----------
    real : (m, n) float array
        The real part (dense, C order).
    rows : (m, r) float array
    cols : (n, r) float array
        The imaginary part's factors.
    sparse : (m, n) scipy.sparse matrix, float, optional
        A sparse part of the imaginary part (the pairs integrated by a finer rule than their
        column's, :func:`wavebody.bem.near_imaginary.near_imaginary`).
    twins : Twins, optional
        Square blocks of A equal to other blocks (identical bodies, :mod:`wavebody.bem.twins`):
        the dense imaginary part copies them rather than forming them.
    """

    ndim = 2
    dtype = np.dtype(np.complex128)

    def __init__(self, real: np.ndarray, rows: np.ndarray, cols: np.ndarray, sparse=None, twins=None):
        real = np.asarray(real, dtype=np.float64)
        if (real.ndim != 2 or rows.shape != (real.shape[0], rows.shape[1])
                or cols.shape != (real.shape[1], rows.shape[1])):
            raise ValueError(f"SplitMatrix: real part {real.shape}, row factors {rows.shape} and column factors "
                             f"{cols.shape} do not fit")
        if sparse is not None and sparse.shape != real.shape:
            raise ValueError(f"SplitMatrix: real part {real.shape} and sparse part {sparse.shape} do not fit")
        self.real = real
        self.rows = np.asarray(rows, dtype=np.float64)
        self.cols = np.asarray(cols, dtype=np.float64)
        self.sparse = None if sparse is None else sparse.tocsr()
        self.twins = twins if twins is not None and real.shape == (twins.n, twins.n) else None

    @property
    def shape(self) -> tuple[int, int]:
        return self.real.shape

    def imag(self) -> np.ndarray:
        """The imaginary part, dense (m, n)."""
        out = self.rows @ self.cols.T if self.twins is None else self._low_rank_twins()
        if self.sparse is not None:
            coo = self.sparse.tocoo()
            np.add.at(out, (coo.row, coo.col), coo.data)
        return out

    def _low_rank_twins(self) -> np.ndarray:
        """rows @ cols.T, the twins' blocks copied: each band of rows formed without the columns
        of the copied block it holds."""
        n = self.shape[0]
        out = np.empty(self.shape)
        starts = sorted({0, n} | {b0 for _, b0, _ in self.twins.copies} | {b0 + m for _, b0, m in self.twins.copies})
        copied = {b0: m for _, b0, m in self.twins.copies}
        for r0, r1 in zip(starts[:-1], starts[1:]):
            if r0 in copied:  # the copy's rows: the columns left and right of its block
                np.matmul(self.rows[r0:r1], self.cols[:r0].T, out=out[r0:r1, :r0])
                np.matmul(self.rows[r0:r1], self.cols[r1:].T, out=out[r0:r1, r1:])
            else:
                np.matmul(self.rows[r0:r1], self.cols.T, out=out[r0:r1])
        return self.twins.fill(out)

    def dense(self, shift: float = 0.0) -> np.ndarray:
        """The complex (m, n) array (plus ``shift`` on the diagonal)."""
        out = np.empty(self.shape, dtype=np.complex128)
        out.real = self.real
        out.imag = self.imag()
        if shift != 0.0:
            out[np.diag_indices(min(self.shape))] += shift
        return out

    def __matmul__(self, v: np.ndarray) -> np.ndarray:
        """A @ v for (n,) or (n, c) ``v``."""
        v = np.asarray(v)
        if v.ndim == 1:
            return (self @ v[:, None])[:, 0]
        return self.rows_times_transpose(v.T).T

    def rows_times_transpose(self, v: np.ndarray, workers: int = 1) -> np.ndarray:
        """v @ A.T for (c, n) ``v`` (GMRES's row-major Krylov vectors): (c, m), C order.

        With v = a + i b: A v^T = R a^T - P Q^T b^T + i (R b^T + P Q^T a^T), the real part R
        times a^T and b^T side by side (one real product with 2c columns, R read by rows: faster
        in GMRES than v^T's rows times R^T). ``workers`` threads share the rows of R
        (:func:`wavebody.bem.linear.matmul_by_rows`)."""
        from wavebody.bem.linear import matmul_by_rows

        v = np.asarray(v)
        c = v.shape[0]
        stacked = np.empty((v.shape[1], 2 * c))  # (n, 2c): a^T | b^T
        stacked[:, :c] = v.real.T
        stacked[:, c:] = v.imag.T
        big = matmul_by_rows(self.real, stacked, workers)  # (m, 2c): R a^T | R b^T
        low = self.rows @ (self.cols.T @ stacked)  # (m, 2c): P Q^T a^T | P Q^T b^T
        if self.sparse is not None:
            low += self.sparse @ stacked
        out = np.empty((c, self.shape[0]), dtype=np.complex128)
        np.subtract(big[:, :c].T, low[:, c:].T, out=out.real)
        np.add(big[:, c:].T, low[:, :c].T, out=out.imag)
        return out
