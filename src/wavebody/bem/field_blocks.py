"""The block partition of the influence of panels on field points (:mod:`wavebody.bem.field_sums`).

Points and panels are split into cluster trees by recursive coordinate bisection; going down both
trees, a pair of clusters far enough apart is a far block (smooth, of low numerical rank: the sums
compress it), a pair of leaves that is not is a near block (summed entry by entry). Also here: the
points far from the whole hull (its skeleton serves them), the points that may be inside it, and
the share of the blocks each worker thread takes.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from wavebody.bem.panels import PanelArrays

__all__ = ["ClusterPairs", "cluster_pairs", "worker_shares", "remote_points", "near_box", "POINT_CLUSTER",
           "PANEL_CLUSTER", "ADMISSIBLE", "SKELETON_DISTANCE"]

#: Field points and panels per leaf of the cluster trees (the near blocks' size).
POINT_CLUSTER = 64
PANEL_CLUSTER = 64
#: A cluster pair is far (compressed) when the distance between their bounding boxes is at least
#: this many times the larger box's diagonal.
ADMISSIBLE = 0.5
#: The points at least this many times the hull's bounding-box diagonal from its box are remote:
#: the whole hull's skeleton serves them.
SKELETON_DISTANCE = 0.5


@dataclass(frozen=True)
class ClusterPairs:
    """The blocks of the (points x panels) influence, in compact form for the kernels.

    Cluster c of the points is ``points[point_start[c]:point_end[c]]`` (indices), of the panels
    ``panels[panel_start[d]:panel_end[d]]``; ``pairs`` (b, 2) holds the (c, d) of each block."""

    points: np.ndarray
    point_start: np.ndarray
    point_end: np.ndarray
    panels: np.ndarray
    panel_start: np.ndarray
    panel_end: np.ndarray
    pairs: np.ndarray


@dataclass
class _Tree:
    """A cluster tree by recursive coordinate bisection: node c holds ``order[start[c]:end[c]]``,
    its bounding box ``lo[c]``, ``hi[c]``, its children ``kids[c]`` (empty for a leaf)."""

    order: np.ndarray
    start: list
    end: list
    lo: list
    hi: list
    kids: list


def _tree(centers: np.ndarray, boxes_lo: np.ndarray, boxes_hi: np.ndarray, leaf: int) -> _Tree:
    order = np.arange(centers.shape[0])
    tree = _Tree(order, [], [], [], [], [])

    def node(a: int, b: int) -> int:
        idx = tree.order[a:b]
        c = len(tree.start)
        tree.start.append(a)
        tree.end.append(b)
        tree.lo.append(boxes_lo[idx].min(axis=0))
        tree.hi.append(boxes_hi[idx].max(axis=0))
        tree.kids.append(())
        if b - a > leaf:
            axis = int(np.argmax(np.ptp(centers[idx], axis=0)))
            tree.order[a:b] = idx[np.argsort(centers[idx, axis], kind="stable")]
            mid = a + (b - a) // 2
            tree.kids[c] = (node(a, mid), node(mid, b))
        return c

    node(0, centers.shape[0])
    return tree


def cluster_pairs(points: np.ndarray, panels: PanelArrays) -> tuple[ClusterPairs, ClusterPairs]:
    """The near and the far blocks of the influence of ``panels`` on ``points``.

    Points and panels are split into cluster trees (recursive coordinate bisection down to
    :data:`POINT_CLUSTER` and :data:`PANEL_CLUSTER`); going down both trees from the roots, a
    pair of clusters whose bounding boxes (the panels' with their corners) are at least
    :data:`ADMISSIBLE` times the larger diagonal apart is a far block (smooth, of low numerical
    rank), a pair of leaves that is not is a near block, and any other pair is split (the larger
    cluster). The far blocks are as large as the geometry allows (an H-matrix partition)."""
    corners = panels.corners
    pt = _tree(points, points, points, POINT_CLUSTER)
    qt = _tree(panels.centers, corners.min(axis=1), corners.max(axis=1), PANEL_CLUSTER)
    near, far = [], []
    todo = [(0, 0)]
    while todo:
        c, d = todo.pop()
        gap = np.maximum(0.0, np.maximum(pt.lo[c] - qt.hi[d], qt.lo[d] - pt.hi[c]))
        diag_p = float(np.linalg.norm(pt.hi[c] - pt.lo[c]))
        diag_q = float(np.linalg.norm(qt.hi[d] - qt.lo[d]))
        if float(np.linalg.norm(gap)) >= ADMISSIBLE * max(diag_p, diag_q):
            far.append((c, d))
        elif not pt.kids[c] and not qt.kids[d]:
            near.append((c, d))
        elif qt.kids[d] and (not pt.kids[c] or diag_q >= diag_p):
            todo += [(c, e) for e in qt.kids[d]]
        else:
            todo += [(e, d) for e in pt.kids[c]]

    def made(blocks):
        arr = np.array(sorted(blocks, key=lambda cd: -(pt.end[cd[0]] - pt.start[cd[0]])
                              * (qt.end[cd[1]] - qt.start[cd[1]])), dtype=np.int64).reshape(-1, 2)
        return ClusterPairs(pt.order.astype(np.int64), np.array(pt.start, np.int64), np.array(pt.end, np.int64),
                            qt.order.astype(np.int64), np.array(qt.start, np.int64), np.array(qt.end, np.int64),
                            arr)

    return made(near), made(far)


def worker_shares(blocks: ClusterPairs, workers: int, far: bool) -> np.ndarray:
    """The worker of each block: the largest first, each to the least loaded worker (the cost of a
    near block its entries, of a far one its rows and columns; numba's parallel loop would cut
    the list into contiguous runs, the large blocks all in the first)."""
    p = blocks.point_end[blocks.pairs[:, 0]] - blocks.point_start[blocks.pairs[:, 0]]
    q = blocks.panel_end[blocks.pairs[:, 1]] - blocks.panel_start[blocks.pairs[:, 1]]
    cost = (p + q).astype(float) if far else (p * q).astype(float)
    load = np.zeros(workers)
    owner = np.empty(cost.size, dtype=np.int64)
    for b in np.argsort(-cost, kind="stable"):
        w = int(np.argmin(load))
        owner[b] = w
        load[w] += cost[b]
    return owner


def remote_points(points: np.ndarray, panels: PanelArrays) -> np.ndarray:
    """The points at least :data:`SKELETON_DISTANCE` times the hull's bounding-box diagonal from
    its box."""
    corners = panels.corners.reshape(-1, 3)
    lo, hi = corners.min(axis=0), corners.max(axis=0)
    gap = np.maximum(0.0, np.maximum(lo - points, points - hi))
    return np.linalg.norm(gap, axis=1) >= SKELETON_DISTANCE * float(np.linalg.norm(hi - lo))


def near_box(points: np.ndarray, panels: PanelArrays) -> np.ndarray:
    """The points that may be inside the hull: within its bounding box (its image above z = 0
    included: a hull cut at z = 0 closes with it)."""
    corners = panels.corners.reshape(-1, 3)
    lo, hi = corners.min(axis=0), corners.max(axis=0)
    hi[2] = max(hi[2], -lo[2])
    pad = 1e-9 * float(np.ptp(corners, axis=0).max())
    return np.all((points >= lo - pad) & (points <= hi + pad), axis=1)
