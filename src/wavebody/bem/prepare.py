"""The frequency-independent stage of a solve: panel geometry, Rankine parts and kernel tables.

:func:`prepare` turns a :class:`~wavebody.bem.problem.Problem` into a :class:`Prepared` solve:
the hull's panel arrays and generalized normals, its influence block (the Rankine terms integrated
once, :mod:`wavebody.bem.assembly`), the deep-water kernel table and, made the first time a
frequency needs them, the lid's blocks. Every frequency of the sweep then starts from it
(:mod:`wavebody.bem.frequency`).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field

import numpy as np

from wavebody.bem.assembly import Block, SymmetricBlock, expansion_disk
from wavebody.bem.panels import PanelArrays, generalized_normals
from wavebody.bem.problem import Problem, horizontal_radius
from wavebody.bem.twins import Twins, find_twins

__all__ = ["Prepared", "prepare"]

log = logging.getLogger(__name__)


@dataclass
class Prepared:
    """A problem ready for its frequencies (see :func:`prepare`).

    Attributes
    ----------
    problem : Problem
    panels : PanelArrays
        The hull's panels (block order of the symmetry).
    normals : (n, n_dof) float
        Generalized normals of the DOFs: of the rigid modes about the rotation centre, or of
        the problem's :class:`~wavebody.modes.ModeSet` (several bodies, generalized modes).
    weighted : (n, n_dof) float
        ``normals`` times the panel areas (m^2, m^3): the loads are their products with the
        potentials.
    hull : Block or SymmetricBlock
        The hull's influence on itself.
    lid_panels : PanelArrays or None
        The lid's panels.
    deep_table, placeholder_table : tuple
        The deep-water kernel table and the finite-depth table's stand-in in deep water.
    size, extent, radius : float
        The hull's largest extent, largest horizontal distance between two points and horizontal
        radius (m, :func:`~wavebody.bem.problem.horizontal_radius`).
    twins : Twins or None
        The hull's bodies that are translated copies of another (:mod:`wavebody.bem.twins`):
        their incident waves and Kochin sums follow from their source's by a phase.
    """

    problem: Problem
    panels: PanelArrays
    normals: np.ndarray
    weighted: np.ndarray
    hull: Block | SymmetricBlock
    lid_panels: PanelArrays | None
    deep_table: tuple
    placeholder_table: tuple
    size: float
    extent: float
    radius: float
    twins: Twins | None = None
    field_cache: dict = field(default_factory=dict)
    _disk: tuple = (np.zeros(2), 0.0)
    _reduced: PanelArrays | None = None
    _lid_blocks: dict = field(default_factory=dict)

    @property
    def direct(self) -> bool:
        """The direct formulation (its blocks hold the dipole matrices)."""
        return self.problem.arguments.formulation == "direct"

    def lid_blocks(self) -> dict:
        """The lid's influence blocks ``{"SL", "LS", "LL"}`` (hull on lid collocation points and
        the reverse, lid on itself), made on first use."""
        if not self._lid_blocks:
            self._lid_blocks.update(_lid_blocks(self))
        return self._lid_blocks


def _lid_blocks(prep: Prepared) -> dict:
    sym, depth, want_d = prep.problem.symmetry, prep.problem.arguments.water_depth, prep.direct
    if sym is not None:
        lid_reduced = PanelArrays.from_mesh(sym.reduced(prep.problem.lid))
        reduced = prep._reduced
        return dict(SL=SymmetricBlock(reduced, lid_reduced, sym, want_d, depth, plane_waves=prep._disk),
                    LS=SymmetricBlock(lid_reduced, reduced, sym, want_d, depth, plane_waves=prep._disk),
                    LL=SymmetricBlock(lid_reduced, lid_reduced, sym, want_d, depth, plane_waves=prep._disk))
    p, lid = prep.panels, prep.lid_panels
    return dict(SL=Block(p, lid, want_d, depth, plane_waves=prep._disk),
                LS=Block(lid, p, want_d, depth, plane_waves=prep._disk),
                LL=Block(lid, lid, want_d, depth, pair_symmetric=True, plane_waves=prep._disk))


def prepare(problem: Problem) -> Prepared:
    """The frequency-independent part of the solve of ``problem``.

    The Rankine parts of the hull's influence are integrated here (the zero- and
    infinite-frequency limits need the source and its free-surface image apart, so they are kept
    apart when the sweep holds one); the lid's wait until a frequency needs them.
    """
    from wavebody.bem.wave_matrices import placeholder_finite_depth_table
    from wavebody.green.infinite_depth import load_deep_water_table

    args, mesh, sym, lid = problem.arguments, problem.hull, problem.symmetry, problem.lid
    p = PanelArrays.from_mesh(mesh)
    nrm = (generalized_normals(p, args.rotation_center, args.dofs) if args.modes is None
           else args.modes.normals(p.centers, p.normals))
    want_d = args.formulation == "direct"
    limits = bool(np.any(args.omega == 0.0) or np.any(np.isinf(args.omega)))
    # one plane-wave expansion of the imaginary parts for every block (the lid's extended system
    # combines their factors): a disk about the symmetry axis, or about the hull's bounding box
    disk = expansion_disk([mesh.vertices] + ([lid.vertices] if lid is not None else []),
                          center=np.zeros(2) if sym is not None else None)
    reduced = None
    twins = _twins(p, p, args.modes)
    if sym is not None:
        reduced = PanelArrays.from_mesh(sym.reduced(mesh))
        hull = SymmetricBlock(reduced, reduced, sym, want_d, args.water_depth, keep_parts=limits, plane_waves=disk,
                              twins=lambda field: _twins(field, reduced, args.modes))
    else:
        hull = Block(p, p, want_d, args.water_depth, keep_parts=limits, pair_symmetric=True, plane_waves=disk,
                     twins=twins)
    t = load_deep_water_table()
    return Prepared(
        problem=problem, panels=p, normals=nrm, weighted=nrm * p.areas[:, None], hull=hull,
        lid_panels=PanelArrays.from_mesh(lid) if lid is not None else None,
        deep_table=(t.meta, t.lut, t.rings, t.coef), placeholder_table=placeholder_finite_depth_table(),
        size=float(np.ptp(mesh.vertices, axis=0).max()),
        extent=float(np.hypot(*np.ptp(mesh.vertices[:, :2], axis=0))),
        radius=horizontal_radius(mesh, sym), twins=twins,
        _disk=disk, _reduced=reduced)


def _twins(field: PanelArrays, src: PanelArrays, modes) -> Twins | None:
    """The identical bodies of a several-body hull (:func:`wavebody.bem.twins.find_twins`), or None."""
    if modes is None or not modes.several:
        return None
    twins = find_twins(field, src, modes.owner(src.centers))
    if twins is not None:
        log.debug("identical bodies: panels %s share their self-influence", twins.copies)
    return twins
