"""``wavebody.solve`` for several bodies or generalized modes: one problem over all the hulls.

The hulls are joined into one mesh and solved together, so the integral equation holds every
interaction; each DOF is a displacement field of one body (:class:`wavebody.modes.ModeSet`).
The statics are each body's, gathered over all the DOFs (:mod:`wavebody.bodies`); the RAOs solve
the coupled equations of motion with the connections and external matrices.

Example
-------
>>> import wavebody as wb
>>> from wavebody.mesh.shapes import vertical_cylinder
>>> hull = vertical_cylinder(radius=1.0, draft=1.0, panels=120)
>>> a = wb.FloatingBody(hull, name="a", dofs=["Heave"])
>>> b = wb.FloatingBody(hull.translated((6.0, 0.0, 0.0)), name="b", dofs=["Heave"],
...                     rotation_center=(6.0, 0.0, 0.0))
>>> ds = wb.solve([a, b], omega=[1.5])
>>> [str(d) for d in ds.radiating_dof.values]
['a__Heave', 'b__Heave']
"""

from __future__ import annotations

import logging
import warnings
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from wavebody import validation
from wavebody.bodies import BodyStatics, Connection, SystemStatics, connection_matrices, system_statics
from wavebody.errors import InputError, WavebodyWarning
from wavebody.field import Field, check_field_points, field_entries
from wavebody.floating_body import FloatingBody
from wavebody.front_steps import hydrodynamics, report_doubts, sweep_kwargs
from wavebody.modes import BodyModes, ModeSet, dof_label
from wavebody.options import SolverOptions

if TYPE_CHECKING:
    import xarray as xr

__all__ = ["solve_system", "prepare_system", "PreparedSystem", "system_dataset", "joined_hulls", "contact_panels",
           "mode_set", "external_matrices"]

log = logging.getLogger(__name__)


# A panel of one body touches another body when its centre lies closer than this fraction of its
# size to a panel centre of the other whose normal is opposite (cosine below CONTACT_COSINE).
CONTACT_DISTANCE = 0.7
CONTACT_COSINE = -0.9


def contact_panels(meshes: Sequence) -> list[np.ndarray]:
    """Per mesh, the (n,) mask of its panels that lie against another body's, facing it: a float
    sliding on a spar (RM3: the float's inner wall on the spar's column). No water is between
    them, so they are not part of the wetted surface (kept, their opposite normals make the
    integral equation nearly singular: on RM3, Haskind's relation off by 16 % in pitch)."""
    from scipy.spatial import cKDTree

    masks = [np.zeros(m.nb_faces, dtype=bool) for m in meshes]
    trees = [cKDTree(m.centers) for m in meshes]
    for a, ma in enumerate(meshes):
        for b, mb in enumerate(meshes):
            if a == b:
                continue
            distance, nearest = trees[b].query(ma.centers)
            size = 2.0 * np.minimum(ma.radii, mb.radii[nearest])
            facing = np.einsum("ij,ij->i", ma.normals, mb.normals[nearest]) < CONTACT_COSINE
            masks[a] |= (distance < CONTACT_DISTANCE * size) & facing
    return masks


def panels_inside(meshes: Sequence) -> list[np.ndarray]:
    """Per mesh, the (n,) mask of its panels whose centres lie clearly inside another body's hull
    (behind the nearest of its panels by more than that panel's size): bodies that intersect,
    whose coefficients would be wrong."""
    from scipy.spatial import cKDTree

    masks = [np.zeros(m.nb_faces, dtype=bool) for m in meshes]
    for b, mb in enumerate(meshes):
        tree = cKDTree(mb.centers)
        low, high = mb.vertices.min(axis=0), mb.vertices.max(axis=0)
        for a, ma in enumerate(meshes):
            if a == b:
                continue
            near = np.all((ma.centers >= low) & (ma.centers <= high), axis=1)
            if not np.any(near):
                continue
            points = ma.centers[near]
            _, nearest = tree.query(points)
            depth = np.einsum("ij,ij->i", points - mb.centers[nearest], mb.normals[nearest])
            masks[a][np.flatnonzero(near)[depth < -2.0 * mb.radii[nearest]]] = True
    return masks


def joined_hulls(bodies: Sequence[FloatingBody]):
    """(hull, lid or None) of all the bodies: their meshes joined in body order, without the
    panels where two bodies touch (:func:`contact_panels`, with a warning); the lids joined when
    every body that has a waterline gives one.

    Raises
    ------
    InputError
        When some bodies give a lid and others do not.
    """
    from wavebody.mesh.mesh import Mesh

    meshes = [b.mesh for b in bodies]
    touching = contact_panels(meshes) if len(meshes) > 1 else [np.zeros(meshes[0].nb_faces, dtype=bool)]
    if any(m.any() for m in touching):
        counts = ", ".join(f"{b.name} {int(m.sum())}" for b, m in zip(bodies, touching) if m.any())
        warnings.warn(f"bodies touch: panels lying against another body's, facing it, are left out of the wetted "
                      f"surface (no water between them): {counts} panels", WavebodyWarning, stacklevel=4)
    inside = panels_inside(meshes) if len(meshes) > 1 else []
    for b, mask in zip(bodies, inside):
        if mask.any():
            where = np.round(b.mesh.centers[mask].mean(axis=0), 3).tolist()
            warnings.warn(f"body '{b.name}': {int(mask.sum())} of its panels lie inside another body (around x, y, z = "
                          f"{where} m): the bodies intersect, and their coefficients are wrong; move them apart",
                          WavebodyWarning, stacklevel=4)
    vertices, faces, offset = [], [], 0
    for m, mask in zip(meshes, touching):
        vertices.append(m.vertices)
        faces.append(m.faces[~mask] + offset)
        offset += m.nb_vertices
    hull = Mesh(np.concatenate(vertices), np.concatenate(faces), name="+".join(b.name for b in bodies))
    lids = [b.lid for b in bodies if b.lid is not None]
    if not lids:
        return hull, None
    if len(lids) != len(bodies):
        missing = [b.name for b in bodies if b.lid is None]
        raise InputError(f"the bodies {missing} give no lid but the others do: give every body its lid, or none "
                         "(the solver then makes them all)")
    lid = lids[0]
    for extra in lids[1:]:
        lid = lid.joined(extra)
    return hull, lid


def mode_set(bodies: Sequence[FloatingBody]) -> ModeSet:
    """The DOFs of all the bodies as a :class:`~wavebody.modes.ModeSet` (a body owns its hull's
    and its lid's panels)."""
    parts = []
    for b in bodies:
        centers = b.mesh.centers if b.lid is None else np.concatenate([b.mesh.centers, b.lid.centers])
        parts.append(BodyModes(b.name, b.all_modes, centers))
    return ModeSet(parts)


def _body_external(body: FloatingBody) -> list[np.ndarray | None]:
    """The body's 6 x 6 external matrices, as given (None where not)."""
    return [body.external_mass, body.external_damping, body.external_stiffness]


def external_matrices(bodies: Sequence[FloatingBody], labels: Sequence[str], connections: Sequence[Connection],
                      given: Sequence[Any]) -> list[np.ndarray]:
    """(mass, damping, stiffness) (n_dof, n_dof): each body's 6 x 6 matrices on its rigid DOFs,
    the connections' springs and dampers, and the matrices ``given`` over all DOFs (None or a
    matrix each)."""
    from wavebody.dofs import DOF_INDEX

    n = len(labels)
    out = [np.zeros((n, n)) for _ in range(3)]
    several = len(bodies) > 1
    for b in bodies:
        rows = [labels.index(dof_label(b.name, d, several)) for d in b.dofs]
        idx = [DOF_INDEX[d] for d in b.dofs]
        for k, m in enumerate(_body_external(b)):
            if m is not None:
                out[k][np.ix_(rows, rows)] += np.asarray(m)[np.ix_(idx, idx)]
    stiffness, damping = connection_matrices(connections, labels)
    out[1] += damping
    out[2] += stiffness
    for k, (name, m) in enumerate(zip(("external_mass", "external_damping", "external_stiffness"), given)):
        if m is not None:
            out[k] += validation.square_matrix(name, m, n, labels)
    return out


def _statics(bodies: Sequence[FloatingBody], rho: float, g: float) -> tuple[SystemStatics, str | None]:
    """The statics over all DOFs and why the RAOs cannot be computed (None when they can)."""
    parts, notes = [], []
    for b in bodies:
        closed = b.mesh.volume > 0.0
        try:
            statics = b.statics(rho=rho, g=g) if closed else None
        except InputError as exc:
            raise InputError(f"body '{b.name}': {exc}") from None
        if not closed:
            notes.append(f"body '{b.name}': no hydrostatics and no RAOs: the hull is open")
        elif b.missing_for_rao:
            notes.append(f"body '{b.name}': {b.missing_for_rao}")
        parts.append(BodyStatics(b.name, b.mesh, statics, b.all_modes, generalized_mass=b.generalized_mass,
                                 generalized_stiffness=b.generalized_stiffness, mass_distribution=b.mass_distribution))
    system = system_statics(parts, rho=rho, g=g)
    return system, ("; ".join(notes) if notes else None)


@dataclass(frozen=True)
class PreparedSystem:
    """Everything of a several-body solve but the hydrodynamics (:func:`prepare_system`).

    Attributes
    ----------
    bodies : tuple of FloatingBody
    hull, lid : Mesh, Mesh or None
        All the hulls joined (touching panels left out) and the lids joined.
    modes : ModeSet
    arguments : validation.SolveArguments
    statics : SystemStatics
    rao_note : str or None
        Why there are no RAOs, or None.
    externals : list of (n_dof, n_dof) float
        External mass, damping and stiffness over all DOFs.
    length_scale : float
    """

    bodies: tuple
    hull: Any
    lid: Any
    modes: ModeSet
    arguments: Any
    statics: SystemStatics
    rao_note: str | None
    externals: list
    length_scale: float

    def solve_kwargs(self, options: SolverOptions, field: Field | None = None) -> dict:
        """The keyword arguments of :func:`wavebody.sweep.driver.solve` for the sweep (with the
        wave field ``field`` asked for)."""
        return sweep_kwargs(self.arguments, self.lid, options, self.modes,
                            field.request() if field is not None else None)

    def fingerprint(self) -> dict:
        """What the results depend on besides the joined hull, in JSON-able form (a run's store)."""
        from wavebody.validation import mesh_digest

        fields = {"labels": list(self.modes.labels)}
        for body, b in zip(self.modes.bodies, self.bodies):
            fields[f"body_{body.name}"] = {"mesh": mesh_digest(b.mesh), "modes": [repr(m) for m in body.modes]}
        if self.lid is not None:
            fields["lid"] = mesh_digest(self.lid)
        return fields


def prepare_system(bodies: Sequence[FloatingBody], *, omega: Any, wave_direction: Any, water_depth: float,
                   rho: float, g: float, length_scale: float, connections: Sequence[Connection] = (),
                   external_mass: Any = None, external_damping: Any = None,
                   external_stiffness: Any = None) -> PreparedSystem:
    """Check the bodies and the arguments, join the hulls, and gather the statics and the
    external matrices (the parameters are :func:`wavebody.solve`'s)."""
    for c in connections:
        if not isinstance(c, Connection):
            raise InputError(f"connections: {type(c).__name__} is not a wavebody.bodies.Connection")
    hull, lid = joined_hulls(bodies)
    modes = mode_set(bodies)
    args = validation.solve_arguments(hull, omega=omega, wave_direction=wave_direction, rho=rho, g=g,
                                      water_depth=water_depth, rotation_center=bodies[0].rotation_center,
                                      dofs=bodies[0].dofs or ("Heave",), warn=False)
    length_scale = validation.positive("length_scale", length_scale, unit="m")
    for b in bodies:
        report_doubts(b.mesh.name, validation.mesh_for_solve(b.mesh, mesh_check=b.mesh_check,
                                                             water_depth=args.water_depth))
    system, note = _statics(bodies, args.rho, args.g)
    externals = external_matrices(bodies, list(modes.labels), connections,
                                  (external_mass, external_damping, external_stiffness))
    return PreparedSystem(bodies=tuple(bodies), hull=hull, lid=lid, modes=modes, arguments=args, statics=system,
                          rao_note=note, externals=externals, length_scale=length_scale)


def system_dataset(prepared: PreparedSystem, raw, field: Field | None = None) -> xr.Dataset:
    """The results dataset of a several-body solve from its hydrodynamics ``raw`` (and the wave
    field ``field`` asked for)."""
    system, note, externals = prepared.statics, prepared.rao_note, prepared.externals
    rao = None
    if note is None:
        from wavebody.motion import system_rao

        rao = system_rao(raw, system, external_mass=externals[0], external_damping=externals[1],
                         external_stiffness=externals[2])
    from wavebody.dataset.builder import build_dataset

    entries, field_attrs = {}, {}
    if field is not None:
        entries, field_attrs = field_entries(raw, rao, field, modes=prepared.modes,
                                             body_names=[b.name for b in prepared.bodies])
    ds = build_dataset(raw, length_scale=prepared.length_scale, statics=system, rao=rao, fields=entries)
    ds.attrs.update(field_attrs)
    ds.attrs["body_name"] = ", ".join(b.name for b in prepared.bodies)
    if note is not None:
        ds.attrs["rao_note"] = note
        log.info("%s", note)
    for text in system.notes:
        log.info("%s", text)
    if system.notes:
        ds.attrs["statics_note"] = "; ".join(system.notes)
    return ds


def solve_system(bodies: Sequence[FloatingBody], *, omega: Any, wave_direction: Any, water_depth: float, rho: float,
                 g: float, options: SolverOptions, length_scale: float, progress: bool,
                 connections: Sequence[Connection] = (), external_mass: Any = None, external_damping: Any = None,
                 external_stiffness: Any = None, field: Field | None = None) -> xr.Dataset:
    """The dataset of :func:`wavebody.solve` for ``bodies`` solved together (the parameters are
    :func:`wavebody.solve`'s)."""
    prepared = prepare_system(bodies, omega=omega, wave_direction=wave_direction, water_depth=water_depth, rho=rho,
                              g=g, length_scale=length_scale, connections=connections, external_mass=external_mass,
                              external_damping=external_damping, external_stiffness=external_stiffness)
    if field is not None:
        check_field_points(field, prepared.hull, [b.name for b in bodies])
    raw = hydrodynamics(prepared.hull, prepared.lid, prepared.arguments, options, progress, modes=prepared.modes,
                        field=field.request() if field is not None else None)
    return system_dataset(prepared, raw, field)
