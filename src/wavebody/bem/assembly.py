"""Assembly of the influence matrices: the Rankine parts once, the wave part per frequency.

A :class:`Block` holds the influence of one set of source panels on one set of collocation points
(the hull on itself, or the hull and the lid on each other): the Rankine terms (the source, its
free-surface image and in finite depth its sea-bed image) are integrated at construction, and
:meth:`Block.matrices` adds the wave part of a frequency. A :class:`SymmetricBlock` holds the
blocks of a symmetric mesh's first part against its images and returns the matrices per character
of the symmetry group (:mod:`wavebody.bem.symmetry`).

The imaginary parts come as separable plane-wave expansions about one horizontal disk
(:func:`expansion_disk`) shared by every block of a solve, so that the lid's extended system can
combine their factors (:class:`~wavebody.bem.split_matrix.SplitMatrix`).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence

import numpy as np

from wavebody.bem.panels import PanelArrays
from wavebody.bem.rankine_matrices import rankine_influence
from wavebody.bem.split_matrix import SplitMatrix
from wavebody.bem.symmetry import Planes, Rotation
from wavebody.errors import SolverError

__all__ = ["Block", "SymmetricBlock", "expansion_disk", "image_fields", "stacked_fields", "dense", "CLUSTER_SIZE"]

#: Panels per cluster of GMRES's block-Jacobi preconditioner (:meth:`Block.cluster_inverse`): the
#: sheared barge's iterations fall with the size (a few hundred panels take in its edges) while the
#: cost of applying the inverses grows with it (docs/performance.md).
CLUSTER_SIZE = 256


class Block:
    """Influence of the panels ``src`` on the collocation points of ``field``.

    The Rankine terms (source, free-surface image and, in finite depth, sea-bed image) are
    integrated once at construction; :meth:`matrices` adds the wave part of one frequency.
    ``pair_symmetric`` says that the collocation points are the panel centroids of ``src`` under
    an involutive horizontal isometry (the identity or a mirror), so that the wave kernel of the
    pair (i, j) also serves the pair (j, i) (see :func:`wavebody.bem.wave_matrices.wave_influence`).
    ``twins`` (:class:`~wavebody.bem.twins.Twins`, with ``pair_symmetric``): the bodies whose block
    on themselves is another body's, copied rather than worked out (Rankine and wave parts, and
    the imaginary parts' near corrections).
    """

    def __init__(self, field: PanelArrays, src: PanelArrays, want_d: bool, water_depth: float,
                 keep_parts: bool = False, pair_symmetric: bool = False, rotation_order: int = 0,
                 plane_waves: tuple[np.ndarray, float] | None = None, twins=None):
        from wavebody.bem.wave_matrices import wave_influence

        self._wave = wave_influence
        self.twins = twins if pair_symmetric and not rotation_order else None
        twins = self.twins
        self.field, self.src, self.want_d = field, src, want_d
        self.water_depth = float(water_depth)
        self._near = None  # the pairs near the free-surface image (their imaginary parts' finer rule)
        self.center, self.reach = expansion_disk([field.centers, src.qpoints.reshape(-1, 3)], plane_waves)
        self.pair_symmetric = bool(pair_symmetric)
        self.rotation_order = int(rotation_order)
        self.finite = bool(np.isfinite(water_depth))
        self.parts = None  # (S0, S1, X0, X1): the source and its free-surface image, if kept
        args = (field.centers, field.normals, src.centers, src.normals, src.corners, src.radii, src.qpoints,
                src.qweights)
        s_r, x_r = rankine_influence(*args, False, 0.0, want_d, twins=twins)
        if keep_parts:  # the zero- and infinite-frequency limits need the source and its image apart
            s_b, x_b = rankine_influence(*args, True, 0.0, want_d, twins=twins)
            self.parts = (s_r, s_b, x_r, x_b)
            s_r, x_r = s_r + s_b, x_r + x_b
        else:  # images added in place: never more than two N x N float arrays
            rankine_influence(*args, True, 0.0, want_d, add_to=(s_r, x_r), twins=twins)
        if self.finite:
            rankine_influence(*args, True, -float(water_depth), want_d, add_to=(s_r, x_r), twins=twins)
        self.s_rankine, self.x_rankine = s_r, x_r
        self._cluster_inverses: dict = {}

    def cluster_inverse(self, shift: float):
        """GMRES's right preconditioner of the systems ``shift`` I + X of this block (a mesh on
        itself) at every frequency: the inverses of the diagonal blocks of the Rankine part,
        -X_rankine / 4 pi + ``shift`` I, over clusters of :data:`CLUSTER_SIZE` nearby panels
        (:class:`~wavebody.bem.iterative.ClusterInverse`); made once per sweep, its inverses formed
        when GMRES first applies it."""
        from wavebody.bem.iterative import ClusterInverse, bisection_clusters
        from wavebody.bem.linear import solver_threads

        key = float(shift)
        if key not in self._cluster_inverses:
            clusters = bisection_clusters(self.field.centers, CLUSTER_SIZE)
            self._cluster_inverses[key] = ClusterInverse(clusters, self.x_rankine, scale=-1.0 / (4.0 * np.pi),
                                                         shift=key, workers=solver_threads())
        return self._cluster_inverses[key]

    def imaginary_factors(self, k: float, tab, ftab):
        """((P_S, Q_S, C_S), (P_X, Q_X, C_X)): the imaginary parts Im S = P_S Q_S^T + C_S and
        Im X = P_X Q_X^T + C_X at the quadrature wavenumber ``k`` (deep water: K).

        The separable parts (:mod:`wavebody.green.propagating`) integrate each column by one rule,
        the one the real parts take for the distant pairs (the centroid, or the panel's Gauss rule
        where k r > 0.5); the sparse C (:func:`~wavebody.bem.near_imaginary.near_imaginary`) moves
        the pairs with a finer rule to it, so that the real and imaginary parts of every entry take
        the same rule."""
        from wavebody.bem.near_imaginary import near_imaginary
        from wavebody.green.propagating import Vertical, column_factors, directions_needed, row_factors

        vertical = Vertical.finite(float(ftab[1]), self.water_depth) if self.finite else Vertical.deep(k)
        m = directions_needed(vertical.k * 2.0 * self.reach)
        f, s = self.field, self.src
        gauss = (k * s.radii > 0.5)[:, None]
        points = np.where(gauss[:, :, None], s.qpoints, s.centers[:, None, :])
        weights = np.where(gauss, s.qweights, np.where(np.arange(s.qweights.shape[1]) == 0, s.areas[:, None], 0.0))
        p_s = row_factors(vertical, f.centers, None, self.center, m)
        # the dipole matrix: the same rows, the columns differentiated along n_xi; K: the reverse
        q_s, q_x = column_factors(vertical, points, weights, s.normals if self.want_d else None, self.center, m)
        if self._near is None:
            from wavebody.bem.near_imaginary import near_pattern

            self._near = (near_pattern(f.centers, s.centers, s.radii), None)
            if self.twins is not None:
                from wavebody.bem.twins import twin_pattern

                self._near = twin_pattern(self._near[0], self.twins)
        c_s, c_x = near_imaginary(k, f.centers, f.normals, s.centers, s.normals, s.areas, s.radii, s.corners,
                                  s.qpoints, s.qweights, self.want_d, self.finite, tab, ftab, *self._near)
        if self.want_d:
            return (p_s, q_s, c_s), (p_s, q_x, c_x)
        return (p_s, q_s, c_s), (row_factors(vertical, f.centers, f.normals, self.center, m), q_s, c_x)

    def matrices(self, k: float, tab, ftab, vn: np.ndarray | None = None, split: bool = False):
        """(S, X) at the quadrature wavenumber ``k`` with the given kernel tables; with ``vn``
        (n_src, c), (S @ vn, X) without storing S.

        The matrices are complex arrays, or with ``split`` :class:`~wavebody.bem.split_matrix.SplitMatrix`
        (real part and the imaginary part's factors: half the memory, half the cost of a product)."""
        f, s = self.field, self.src
        s_re, x_re = self._wave(k, f.centers, f.normals, s.centers, s.normals, s.areas, s.radii, s.corners, s.qpoints,
                                s.qweights, self.s_rankine, self.x_rankine, self.want_d, self.finite, tab, ftab,
                                self.pair_symmetric, vn, self.rotation_order, self.twins)
        (p_s, q_s, c_s), (p_x, q_x, c_x) = self.imaginary_factors(k, tab, ftab)
        x = SplitMatrix(x_re, p_x, q_x, c_x, twins=self.twins)
        if vn is not None:
            sv = s_re + 1j * (p_s @ (q_s.T @ vn) + c_s @ vn)  # s_re: (Re S) @ vn
        else:
            sv = SplitMatrix(s_re, p_s, q_s, c_s, twins=self.twins)
        if split:
            return sv, x
        x_re = s_re = None
        return (sv if vn is not None else dense(sv)), dense(x)


def dense(a) -> np.ndarray:
    """The complex array of a SplitMatrix, its real part freed as soon as copied."""
    out = a.dense()
    a.real = None
    return out


def expansion_disk(points: Sequence[np.ndarray], given: tuple[np.ndarray, float] | None = None,
                    center: np.ndarray | None = None) -> tuple[np.ndarray, float]:
    """(centre, radius) of a horizontal disk holding ``points`` (the plane-wave expansion of the
    imaginary parts): ``given``, checked, or about ``center`` (by default the centre of their
    horizontal bounding box)."""
    xy = np.concatenate([np.asarray(p)[:, :2] for p in points])
    if given is None:
        if center is None:
            center = 0.5 * (xy.min(axis=0) + xy.max(axis=0)) if xy.size else np.zeros(2)
        reach = float(np.sqrt(((xy - center) ** 2).sum(axis=1).max())) if xy.size else 0.0
        return np.asarray(center, dtype=float), reach
    center, reach = np.asarray(given[0], dtype=float), float(given[1])
    far = float(np.sqrt(((xy - center) ** 2).sum(axis=1).max())) if xy.size else 0.0
    if far > reach * (1.0 + 1e-9) + 1e-12:
        raise ValueError(f"a point is {far:.6g} m from the expansion centre, beyond the radius {reach:.6g} m given")
    return center, reach


def image_fields(field: PanelArrays, sym: Planes | Rotation) -> list[PanelArrays]:
    """``field`` moved by every element of the group ``sym`` (identity first): the collocation
    points, normals, corners and quadrature points transformed, areas and radii kept."""
    def moved(a: np.ndarray) -> list[np.ndarray]:
        return [np.ascontiguousarray(b.reshape(a.shape)) for b in sym.images(a.reshape(-1, 3))]

    parts = zip(*(moved(a) for a in (field.centers, field.normals, field.corners, field.qpoints)))
    return [dataclasses.replace(field, centers=c, normals=n, corners=k, qpoints=q) for c, n, k, q in parts]


def stacked_fields(fields: Sequence[PanelArrays]) -> PanelArrays:
    """One PanelArrays holding the panels of ``fields`` one after the other."""
    if len(fields) == 1:
        return fields[0]
    return PanelArrays(*(np.ascontiguousarray(np.concatenate([getattr(f, name) for f in fields]))
                         for name in ("centers", "normals", "areas", "radii", "corners", "qpoints", "qweights")))


class SymmetricBlock:
    """The per-character blocks S_chi, X_chi of a symmetric influence (see :mod:`wavebody.bem.symmetry`).

    ``field`` and ``src`` are the first blocks of two meshes in block order (the half, quarter or
    sector). Mirror planes: one :class:`Block` per mirror image g holds the influence of ``src``
    on the mirrored collocation points g x_i (an involution: the kernel of (i, j) serves (j, i)
    when ``field is src``). Rotation: one block for the identity and one for the collocation
    points of the n - 1 other rotations stacked (a rotation by 2 pi p / n, p != 0, is not an
    involution for n > 2, but its inverse is the rotation n - p: when ``field is src`` the kernel
    of (p, i, j) serves (n - p, j, i)). The characters' matrices are the sums
    sum_g conj(chi(g)) A(g x_i, H_j) (:meth:`~wavebody.bem.symmetry.Planes.combine`,
    :meth:`~wavebody.bem.symmetry.Rotation.combine`, the latter an FFT over the blocks).
    ``twins``, when ``field is src``: a function of a block's collocation points that gives its
    identical bodies (:class:`~wavebody.bem.twins.Twins` or None) for the pair-symmetric blocks.
    """

    def __init__(self, field: PanelArrays, src: PanelArrays, sym: Planes | Rotation, want_d: bool,
                 water_depth: float, keep_parts: bool = False, plane_waves: tuple[np.ndarray, float] | None = None,
                 twins=None):

        self.sym = sym
        self.shape = (sym.order, field.n, src.n)
        images = image_fields(field, sym)
        rotation = 0
        if isinstance(sym, Rotation):
            groups = [(images[:1], field is src), (images[1:], False)]
            rotation = sym.order if field is src else 0
        else:
            groups = [([image], field is src) for image in images]
        self.blocks = [Block(stacked_fields(fields), src, want_d, water_depth, keep_parts=keep_parts,
                              pair_symmetric=pair, rotation_order=rotation if len(fields) > 1 else 0,
                              plane_waves=plane_waves,
                              twins=twins(fields[0]) if twins is not None and pair and len(fields) == 1 else None)
                       for fields, pair in groups if fields]

    def _combined(self, per_block: list[np.ndarray]) -> np.ndarray:
        """The (|G|, m, n) character sums of the blocks' matrices (stacked in group order)."""
        return self.sym.combine(np.concatenate(per_block, axis=0).reshape(self.shape))

    def limit_matrices(self, sign: float) -> list[tuple[np.ndarray, np.ndarray]]:
        """[(S_chi, X_chi)] of the zero (``sign`` = 1) or infinite (-1) frequency limit, as the
        full system uses them: -(R0 + sign R1) / 4 pi."""
        s = self._combined([b.parts[0] + sign * b.parts[1] for b in self.blocks])
        x = self._combined([b.parts[2] + sign * b.parts[3] for b in self.blocks])
        return [(-s[c] / (4 * np.pi), -x[c] / (4 * np.pi)) for c in range(self.shape[0])]

    def matrices(self, k: float, tab, ftab) -> list[tuple[np.ndarray, np.ndarray]]:
        """[(S_chi, X_chi)] for every character chi, at the quadrature wavenumber ``k``.

        Each block's matrices come split (real part, low-rank and sparse imaginary parts): the
        character sums are taken of the real parts and of the row factors (the column factors are
        the source panels', shared by every image), and the complex matrices are formed once, per
        character (a fraction of the cost of forming every image's complex matrix, and no stack of
        them in memory: docs/performance.md)."""
        per_block = [b.matrices(k, tab, ftab, split=True) for b in self.blocks]
        s = self._combined_split([m[0] for m in per_block])
        x = self._combined_split([m[1] for m in per_block])
        return list(zip(s, x))

    def _combined_split(self, mats: list) -> np.ndarray:
        """The (|G|, m, n) complex character sums of the blocks' SplitMatrix (stacked in group order)."""
        order, m, n = self.shape
        cols = mats[0].cols
        if not all(np.array_equal(a.cols, cols) for a in mats[1:]):  # one expansion for all: never expected
            raise SolverError("internal: the images' blocks have different column factors")
        rows = self.sym.combine(np.concatenate([a.rows for a in mats], axis=0).reshape(order, m, -1))
        sparse = []  # per image with a sparse correction: (image, flat index in (m, n), values)
        first = 0
        for a in mats:
            if a.sparse is not None and a.sparse.nnz:
                coo = a.sparse.tocoo()
                sparse.append((first + coo.row // m, (coo.row % m) * n + coo.col, coo.data))
            first += a.shape[0] // m
        real = np.concatenate([a.real for a in mats], axis=0).reshape(self.shape)
        for a in mats:  # copied: the images' real parts are freed before the sums are formed (peak memory)
            a.real = None
        if isinstance(self.sym, Rotation):
            # complex characters (an FFT over the images): the real parts and the sparse imaginary
            # corrections in one complex stack, transformed at once
            stack = real.astype(np.complex128)
            real = None
            for image, flat, values in sparse:
                stack.reshape(order, -1)[image, flat] += 1j * values  # one entry per (image, pair)
            out = self.sym.combine(stack)
            stack = None
            low = np.matmul(rows, cols.T)  # (|G|, m, n): the separable imaginary parts' character sums
            low *= 1j
            out += low
            return out
        # real characters (mirror planes): real sums, the complex matrices formed once; the sparse
        # corrections on the union of their patterns, (|G|, u), summed like the dense parts
        out = np.empty(self.shape, dtype=np.complex128)
        out.real = self.sym.combine(real)
        real = None
        out.imag = np.matmul(rows, cols.T)  # the separable imaginary parts' character sums
        if sparse:
            where, column = np.unique(np.concatenate([f for _, f, _ in sparse]), return_inverse=True)
            per_image = np.zeros((order, where.size))
            per_image[np.concatenate([i for i, _, _ in sparse]), column] = np.concatenate([v for _, _, v in sparse])
            out.reshape(order, -1)[:, where] += 1j * self.sym.combine(per_image)
        return out
