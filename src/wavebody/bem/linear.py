"""Dense linear solve: factor once per frequency, solve every right-hand side in one call.

:func:`solve_system` is the entry point of the solver: below :data:`ITERATIVE_MIN_UNKNOWNS` it
factors (:func:`factor_and_solve`), above it runs GMRES on all right-hand sides at once
(:mod:`wavebody.bem.iterative`), which costs O(N^2) per iteration against O(N^3) for the LU,
and falls back to the LU for any column that does not converge.

After the LU factorisation, LAPACK's ``gecon`` estimates the reciprocal condition number of the
matrix in the 1-norm from the factors, in O(N^2) operations (negligible next to the O(N^3)
factorisation). A system whose estimate is below :data:`SINGULAR_RCOND` is refused as singular,
one below :data:`ILL_CONDITIONED_RCOND` is solved with a logged warning, and a solution with
non-finite values is refused: a bad frequency is never passed on silently.

Example
-------
>>> import numpy as np
>>> from wavebody.bem.linear import factor_and_solve
>>> factor_and_solve(np.array([[2.0, 0.0], [0.0, 4.0]]), np.array([[2.0], [2.0]]), label="omega = 1 rad/s")
array([[1. ],
       [0.5]])
>>> factor_and_solve(np.ones((2, 2)), np.ones((2, 1)), label="omega = 1 rad/s")  # doctest: +ELLIPSIS
Traceback (most recent call last):
...
wavebody.errors.SolverError: omega = 1 rad/s: the boundary-element system is singular ...
"""

from __future__ import annotations

import functools
import logging
import math

import numpy as np
import scipy.linalg
from scipy.linalg.lapack import get_lapack_funcs

from wavebody.bem.split_matrix import SplitMatrix
from wavebody.errors import SolverError

logger = logging.getLogger(__name__)


@functools.lru_cache(maxsize=1)
def _controller():
    from threadpoolctl import ThreadpoolController

    return ThreadpoolController()


def blas_threads(n: int):
    """Context manager: BLAS (OpenBLAS, MKL) runs on ``n`` threads inside it.

    The solver runs its many small products (loads, right-hand sides, the blocks of a symmetric
    solve) on one thread and only the large systems on several: on a 2-core machine a
    multi-threaded BLAS call on a few hundred unknowns spends much of its time waking its threads
    (docs/performance.md)."""
    return _controller().limit(limits=max(1, int(n)), user_api="blas")


@functools.lru_cache(maxsize=8)
def thread_pool(workers: int, purpose: str):
    """A persistent pool of ``workers`` threads for the small systems of a symmetric solve
    (numpy's LAPACK and matrix products release the GIL); kept for the process rather than
    started at every frequency, which costs a measurable time per frequency (docs/performance.md).
    One pool per ``purpose``, so that a task of one pool may wait on another pool's tasks without
    a deadlock."""
    from concurrent.futures import ThreadPoolExecutor

    return ThreadPoolExecutor(max_workers=int(workers), thread_name_prefix=f"wavebody-{purpose}")


def solver_threads() -> int:
    """The threads the solver's kernels use (numba's setting: cores / processes in a sweep)."""
    import numba

    return int(numba.get_num_threads())


#: :func:`matmul_by_rows` shares a product out when it has at least this many multiply-adds
#: (below, handing a part to a thread costs more than it saves: a wake-up takes 50-80 us here).
PARALLEL_PRODUCT_MIN = 20_000_000


def run_parts(task, count: int) -> list:
    """``[task(0), ..., task(count - 1)]``, run on ``count`` threads: the calling one runs
    ``task(0)``, a persistent pool the others.

    Why not BLAS's own threads for the large products of GMRES: OpenBLAS keeps its idle threads
    spinning for about 60 ms after each multi-threaded call, and the compiled kernels that follow
    (the next frequency's assembly, on every core) then share a core with one of them
    (docs/performance.md). These threads wait asleep; each calls BLAS on the thread count set
    (one, in GMRES)."""
    if count <= 1:
        return [task(0)]
    pending = [thread_pool(count - 1, "parts").submit(task, k) for k in range(1, count)]
    first = task(0)
    return [first] + [p.result() for p in pending]


def matmul_by_rows(left: np.ndarray, right: np.ndarray, workers: int) -> np.ndarray:
    """``left @ right`` with the rows of ``left`` shared out over ``workers`` threads
    (:func:`run_parts`); a product below :data:`PARALLEL_PRODUCT_MIN` multiply-adds in one call.

    Parameters
    ----------
    left : (m, k) array
    right : (k, c) array
    workers : int

    Returns
    -------
    (m, c) array, C order
    """
    m = left.shape[0]
    out = np.empty((m, right.shape[1]), dtype=np.result_type(left.dtype, right.dtype))
    workers = min(int(workers), m)
    if workers <= 1 or left.size * right.shape[1] < PARALLEL_PRODUCT_MIN:
        np.matmul(left, right, out=out)
        return out
    cuts = np.linspace(0, m, workers + 1).astype(int)

    def part(w: int) -> None:
        np.matmul(left[cuts[w]:cuts[w + 1]], right, out=out[cuts[w]:cuts[w + 1]])

    run_parts(part, workers)
    return out


#: "auto" uses GMRES from this many unknowns up: with the block GMRES and its cluster
#: preconditioner it beats the LU from a few hundred unknowns (docs/performance.md); the small
#: systems of a symmetric solve are solved together by the stacked LU, which stays faster.
ITERATIVE_MIN_UNKNOWNS = 600
#: Relative residual at which a GMRES column stops by default: far below the discretisation error.
DEFAULT_RTOL = 1e-9
#: GMRES iterations before a column is handed to the LU (the systems converge in 10 to 25).
MAX_ITERATIONS = 80
#: "auto": GMRES does at most GMRES_BUDGET x N column products (about the flops of the LU; the
#: columns that have converged no longer count), and does not start when that allows fewer than
#: MIN_ITERATIONS iterations of all m right-hand sides.
GMRES_BUDGET = 0.3
MIN_ITERATIONS = 8
METHODS = ("auto", "lu", "gmres")

#: Below this reciprocal condition number (1-norm estimate) the system is singular: refused.
SINGULAR_RCOND = 1e-12
#: Below this one it is ill-conditioned (about half the significant digits lost): a warning is logged.
ILL_CONDITIONED_RCOND = 1e-8

_HINT = ("duplicate, overlapping or degenerate panels? an irregular frequency without irregular-frequency "
         "removal?")


def _first_bad(values: np.ndarray) -> str:
    """'k of n entries are non-finite, the first at (i, j)' for messages."""
    bad = ~np.isfinite(values)
    where = tuple(int(i) for i in np.unravel_index(int(np.flatnonzero(bad)[0]), values.shape))
    return f"{int(bad.sum())} of {values.size} entries are non-finite (nan or inf), the first at {where}"


def _check_finite(a: np.ndarray | None, b: np.ndarray, where: str) -> None:
    """Refuse a system whose matrix (unless None) or right-hand side holds NaN or inf, naming the
    first entry."""
    if a is not None and not np.all(np.isfinite(a)):
        raise SolverError(f"{where}: the influence matrix has non-finite entries: {_first_bad(a)}")
    if not np.all(np.isfinite(b)):
        raise SolverError(f"{where}: the right-hand side has non-finite entries: {_first_bad(b)}")


def _norm1(a: np.ndarray, block: int = 512) -> float:
    """The 1-norm (largest column sum of |a|), by blocks of columns (no N x N temporary)."""
    return max(float(np.abs(a[:, j:j + block]).sum(axis=0).max()) for j in range(0, a.shape[1], block))


def factor_and_solve(matrix: np.ndarray, rhs: np.ndarray, *, label: str = "") -> np.ndarray:
    """Solve ``matrix @ x = rhs`` for all columns of ``rhs`` with one LU factorisation.

    Parameters
    ----------
    matrix : (n, n) float or complex array
        The system matrix; it may be overwritten (the factors are stored in place when its
        layout allows).
    rhs : (n,) or (n, m) array
        Right-hand sides.
    label : str
        What is being solved, for messages: typically ``"omega = 1.5 rad/s"``.

    Returns
    -------
    (n,) or (n, m) array
        The solution.

    Raises
    ------
    SolverError
        Naming ``label``: if the matrix or right-hand side holds non-finite entries, the matrix
        is singular to working precision (reciprocal condition estimate below
        :data:`SINGULAR_RCOND`), or the solution holds non-finite values.

    Notes
    -----
    An ill-conditioned system (estimate below :data:`ILL_CONDITIONED_RCOND`) is solved, and a
    warning is logged on ``wavebody.bem.linear`` saying how many digits may be lost.
    """
    where = label or "linear solve"
    a = np.asarray(matrix)
    b = np.asarray(rhs)
    if a.ndim != 2 or a.shape[0] != a.shape[1] or a.shape[0] == 0:
        raise SolverError(f"{where}: the system matrix must be square and non-empty, got shape {a.shape}")
    if b.ndim not in (1, 2) or b.shape[0] != a.shape[0]:
        raise SolverError(f"{where}: the right-hand side has shape {b.shape}, the matrix {a.shape}")
    _check_finite(a, b, where)
    anorm = _norm1(a)  # taken before the factors overwrite a
    # LAPACK works in Fortran order: a C-ordered matrix is factored as its transpose (a view, so
    # the factors overwrite it in place instead of a copy being made), A^T = P L U, and A x = b is
    # solved with the transposed factors; the 1-norm condition of A is the inf-norm one of A^T
    transposed = a.flags.c_contiguous and not a.flags.f_contiguous
    work = a.T if transposed else a
    getrf, gecon = get_lapack_funcs(("getrf", "gecon"), (work,))
    lu, piv, info = getrf(work, overwrite_a=True)
    if info < 0:  # pragma: no cover - an argument error inside LAPACK
        raise SolverError(f"{where}: LU factorisation failed (LAPACK getrf info = {info})")
    if info > 0:  # an exactly zero pivot
        rcond = 0.0
    else:
        rcond, _ = gecon(lu, anorm, norm="I" if transposed else "1")
        rcond = float(rcond)
    if not rcond >= SINGULAR_RCOND:  # also catches a nan estimate
        raise SolverError(
            f"{where}: the boundary-element system is singular (reciprocal condition number {rcond:.1e} "
            f"< {SINGULAR_RCOND:.0e}, {a.shape[0]} unknowns); {_HINT}"
        )
    if rcond < ILL_CONDITIONED_RCOND:
        logger.warning(
            "%s: the boundary-element system is ill-conditioned (reciprocal condition number %.1e): about %d "
            "significant digits may be lost; %s", where, rcond, int(-math.log10(rcond)), _HINT)
    x = scipy.linalg.lu_solve((lu, piv), b, trans=1 if transposed else 0, check_finite=False)
    if not np.all(np.isfinite(x)):
        raise SolverError(f"{where}: the solution has non-finite values ({_first_bad(x)}): the system is too "
                          f"badly scaled to solve; {_HINT}")
    return x


#: largest size of the systems :func:`solve_stacked` takes (their inverses are then cheap)
STACKED_MAX = 160


def solve_stacked(matrices: np.ndarray, rhs: np.ndarray, *, label: str = "", shift: float = 0.0) -> np.ndarray:
    """Solve ``(matrices[c] + shift I) @ x[c] = rhs[c]`` for a stack of small systems in one call.

    The blocks of a symmetric solve with many elements (a rotation by 360/n degrees gives n systems
    of a few tens of unknowns) cost more in per-call overhead than in arithmetic when solved one by
    one; here LAPACK runs over the whole stack inside numpy.

    Parameters
    ----------
    matrices : (c, n, n) float or complex array, n <= :data:`STACKED_MAX`
        The system matrices (kept).
    rhs : (c, n, m) array
        Right-hand sides.
    label : str
        What is being solved, for messages.
    shift : float
        Added to every diagonal.

    Returns
    -------
    (c, n, m) array

    Raises
    ------
    SolverError
        As :func:`factor_and_solve` (non-finite entries, a singular system, a non-finite solution),
        naming the system of the stack. The condition number is the exact 1-norm one (the inverses
        are cheap at these sizes), judged against the same :data:`SINGULAR_RCOND` and
        :data:`ILL_CONDITIONED_RCOND`.
    """
    where = label or "linear solve"
    a = np.asarray(matrices)
    b = np.asarray(rhs)
    if a.ndim != 3 or a.shape[1] != a.shape[2] or a.shape[1] == 0 or a.shape[1] > STACKED_MAX:
        raise SolverError(f"{where}: a stack of square systems of at most {STACKED_MAX} unknowns is needed, got "
                          f"shape {a.shape}")
    if b.ndim != 3 or b.shape[:2] != a.shape[:2]:
        raise SolverError(f"{where}: the right-hand sides have shape {b.shape}, the matrices {a.shape}")
    _check_finite(a, b, where)
    full = a.astype(np.result_type(a.dtype, b.dtype, np.float64), copy=True)
    if shift != 0.0:
        full[:, np.arange(a.shape[1]), np.arange(a.shape[1])] += shift
    # halves of the stack on two threads (numpy's LAPACK and matrix products release the GIL)
    workers = min(solver_threads(), 2) if a.shape[0] >= 8 else 1
    if workers > 1:
        cut = a.shape[0] // 2
        halves = (slice(0, cut), slice(cut, None))
        parts = list(thread_pool(2, "stacked").map(lambda sl: _inverse_and_solution(full[sl], b[sl]), halves))
        x = np.concatenate([part[0] for part in parts])
        rcond = np.concatenate([part[1] for part in parts])
    else:
        x, rcond = _inverse_and_solution(full, b)
    worst = int(np.argmin(rcond))
    if not rcond[worst] >= SINGULAR_RCOND:
        raise SolverError(
            f"{where}: the boundary-element system is singular (block {worst} of {a.shape[0]}: reciprocal "
            f"condition number {rcond[worst]:.1e} < {SINGULAR_RCOND:.0e}, {a.shape[1]} unknowns); {_HINT}")
    if rcond[worst] < ILL_CONDITIONED_RCOND:
        logger.warning(
            "%s: the boundary-element system is ill-conditioned (block %d of %d: reciprocal condition number %.1e): "
            "about %d significant digits may be lost; %s", where, worst, a.shape[0], rcond[worst],
            int(-math.log10(rcond[worst])), _HINT)
    if not np.all(np.isfinite(x)):
        raise SolverError(f"{where}: the solution has non-finite values ({_first_bad(x)}): the system is too "
                          f"badly scaled to solve; {_HINT}")
    return x


def _inverse_and_solution(full: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(x, rcond) for a stack: x = full^-1 b with one step of refinement (as accurate as an LU
    solve), rcond the exact 1-norm reciprocal condition number of each system (0 if singular)."""
    try:
        inverse = np.linalg.inv(full)
    except np.linalg.LinAlgError:  # an exactly zero pivot somewhere: find which system
        inverse = np.zeros_like(full)
        for c in range(full.shape[0]):
            try:
                inverse[c] = np.linalg.inv(full[c])
            except np.linalg.LinAlgError:
                inverse[c] = np.inf
    with np.errstate(over="ignore", invalid="ignore"):
        rcond = 1.0 / (np.abs(full).sum(axis=1).max(axis=1) * np.abs(inverse).sum(axis=1).max(axis=1))
        x = np.matmul(inverse, b)
        x += np.matmul(inverse, b - np.matmul(full, x))
    return x, np.where(np.isfinite(rcond), rcond, 0.0)


def solve_system(matrix: np.ndarray, rhs: np.ndarray, *, label: str = "", method: str = "auto",
                 rtol: float | np.ndarray = DEFAULT_RTOL, shift: float = 0.0, overwrite: bool = False,
                 memory: dict | None = None, precondition=None) -> np.ndarray:
    """Solve ``(matrix + shift I) @ x = rhs`` by LU or GMRES, chosen by size.

    Parameters
    ----------
    matrix : (n, n) float or complex array, or :class:`~wavebody.bem.split_matrix.SplitMatrix`
        The system matrix: kept unless ``overwrite`` (the LU then factors it in place; a
        SplitMatrix is made dense for the LU, and kept).
    rhs : (n,) or (n, m) array
        Right-hand sides.
    label : str
        What is being solved, for messages (``"omega = 1.5 rad/s"``).
    method : {"auto", "lu", "gmres"}
        ``"auto"``: GMRES from :data:`ITERATIVE_MIN_UNKNOWNS` unknowns up, the LU below.
    rtol : float or (m,) array
        Relative residual per column at which GMRES stops (ignored by the LU).
    shift : float
        Added to the diagonal (the 1/2 of a second-kind equation).
    overwrite : bool
        Allow the LU to overwrite ``matrix`` (saves a copy when the caller does not need it).
    memory : dict, optional
        Kept by the caller across a sweep: with ``"auto"``, a system size on which GMRES once
        gave up is solved by the LU from then on (the convergence changes little from one
        frequency to the next).
    precondition : callable, optional
        GMRES's right preconditioner (see :func:`wavebody.bem.iterative.gmres`; the LU ignores it),
        e.g. :class:`wavebody.bem.iterative.TrailingBlockInverse` for the lid's extended system.

    Returns
    -------
    (n,) or (n, m) array
        The solution.

    Raises
    ------
    SolverError
        As :func:`factor_and_solve`, and for an unknown ``method``.
    """
    if method not in METHODS:
        raise SolverError(f"linear solver {method!r} unknown (allowed: {', '.join(METHODS)})")
    split = isinstance(matrix, SplitMatrix)
    a = matrix if split else np.asarray(matrix)
    b = np.asarray(rhs)

    def lu(columns):
        if split:
            full = a.dense()
        else:
            full = a if overwrite and a.dtype.kind in "fc" else a.astype(np.result_type(a.dtype, np.float64), copy=True)
        if shift != 0.0:
            full[np.diag_indices(full.shape[0])] += shift
        return factor_and_solve(full, columns, label=label)

    n = a.shape[0] if a.ndim == 2 else 0
    use_gmres = method == "gmres" or (method == "auto" and n >= ITERATIVE_MIN_UNKNOWNS)
    if not use_gmres or b.ndim not in (1, 2) or a.ndim != 2 or a.shape != (n, n) or b.shape[0] != n:
        return lu(b)
    from wavebody.bem.iterative import gmres

    where = label or "linear solve"
    # the right-hand sides only: a non-finite matrix entry makes every residual NaN from the first
    # product on, GMRES stops there and the LU below refuses the matrix, naming the entry (a scan
    # of the N x N matrix here would cost a few per cent of the frequency)
    _check_finite(None, b, where)
    cols = b.reshape(n, -1)
    # one GMRES iteration costs about 8 N^2 flops per running column, the LU 8/3 N^3: past about
    # N / 3 column products the LU is cheaper, so GMRES stops as soon as its convergence rate
    # predicts more than that
    budget = GMRES_BUDGET * n
    if method == "auto" and (budget < MIN_ITERATIONS * cols.shape[1] or (memory is not None and memory.get(n) == "lu")):
        return lu(b)
    # a non-finite matrix entry is reported by the LU below, not as numpy's warnings on the way
    # there; BLAS on one thread, the large products shared out by GMRES itself (matmul_by_rows)
    with np.errstate(invalid="ignore", over="ignore"), blas_threads(1):
        x, ok, iterations = gmres(a, cols, tol=rtol, max_iter=MAX_ITERATIONS, shift=shift,
                                  predict=method == "auto", budget=budget if method == "auto" else None,
                                  precondition=precondition, workers=solver_threads())
    logger.debug("%s: GMRES, %d unknowns, %d right-hand sides, %d iterations", where, n, cols.shape[1], iterations)
    if not ok.all() or not np.all(np.isfinite(x)):
        bad = np.flatnonzero(~ok | ~np.all(np.isfinite(x), axis=0))
        logger.info("%s: GMRES would not converge within its budget (%d iterations done) for %d of %d right-hand "
                    "sides; solving them by LU", where, iterations, bad.size, cols.shape[1])
        x[:, bad] = lu(cols[:, bad])
        if memory is not None:
            memory[n] = "lu"
    return x.reshape(b.shape)
