"""The records of a case file: the frozen dataclasses that :mod:`wavebody.cli.case` fills.

One record per section (:class:`Environment`, :class:`BodySpec` with its :class:`ShapeSpec`,
:class:`Waves`, :class:`Output`; the ``[solver]`` section is :class:`~wavebody.options.SolverOptions`,
shared with the API); :class:`~wavebody.cli.case.Case` gathers them. The values are already
checked and in SI units (directions in radians) when a record is built by the parser.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from wavebody.dofs import DOF_NAMES

Vector3 = tuple[float, float, float]


@dataclass(frozen=True)
class Environment:
    """Water and gravity.

    Attributes
    ----------
    depth : float
        Water depth h (m), > 0, or inf for deep water.
    rho : float
        Water density (kg/m^3), > 0.
    g : float
        Acceleration of gravity (m/s^2), > 0.
    """

    depth: float = math.inf
    rho: float = 1025.0
    g: float = 9.81


@dataclass(frozen=True)
class ShapeSpec:
    """A built-in hull shape of :mod:`wavebody.mesh.shapes` and its (validated) arguments.

    Attributes
    ----------
    shape : str
        ``"sphere"``, ``"vertical_cylinder"`` or ``"box"``.
    parameters : tuple of (str, value) pairs
        Keyword arguments as given in the case file (lengths in m), minus ``shape``.
    """

    shape: str
    parameters: tuple[tuple[str, Any], ...] = ()

    @property
    def kwargs(self) -> dict[str, Any]:
        """The parameters as a keyword-argument dictionary."""
        return dict(self.parameters)


@dataclass(frozen=True)
class ModeSpec:
    """A generalized mode tabulated in a file: the deflection along ``direction`` against the
    normalised position (0..1) along ``axis`` over the body's length (m per unit amplitude).

    Attributes
    ----------
    name : str
    positions, values : tuple of float
        The table's first column and the column asked for.
    axis, direction : {"x", "y", "z"}
    file : pathlib.Path
        The file read (for messages).
    """

    name: str
    positions: tuple[float, ...]
    values: tuple[float, ...]
    axis: str
    direction: str
    file: Path


@dataclass(frozen=True)
class BodySpec:
    """The floating body: its mesh and (optional) mass properties.

    Attributes
    ----------
    mesh : pathlib.Path or ShapeSpec
        An existing mesh file (absolute path) or a built-in shape.
    mass : float, "displaced" or None
        Mass (kg), or ``"displaced"`` for rho times the immersed volume; None when not given.
    center_of_mass, rotation_center : (3,) tuple of float or None
        Points (m); None when not given.
    inertia : 3 x 3 tuple of tuples of float or None
        Inertia matrix about the centre of mass (kg m^2).
    radii_of_gyration : (3,) tuple of float or None
        Radii of gyration about the centre of mass (m), instead of ``inertia``.
    dofs : tuple of str
        Rigid-body DOFs, in the canonical order of :data:`~wavebody.dofs.DOF_NAMES`; the
        others are held fixed in the equations of motion.
    free_floating : bool
        Require equilibrium (mass = displaced mass, G above the centre of buoyancy); false for a
        moored body whose moorings balance the difference.
    external_mass, external_damping, external_stiffness : 6 x 6 tuples or None
        Extra matrices in the equations of motion (moorings, power take-off), SI units.
    translation : (3,) tuple of float
        Shift (m) of a mesh file from the body's own frame into the global one (WAMIT's XBODY),
        applied before the cut at z = 0; zero for none.
    lid : pathlib.Path or None
        A mesh file of the interior waterplane (e.g. HAMS's ``WaterplaneMesh.pnl``) used as the
        lid of the irregular-frequency removal; None: the panels in z = 0 of the hull file, if any,
        else a lid made by the solver.
    mesh_check : {"error", "warn"}
        What the mesh check's errors do: stop the run, or only warn (for a mesh that another
        code runs and that the checker doubts).
    name : str or None
        The body's name (required with several bodies); None: the mesh's.
    modes : tuple of ModeSpec
        Generalized modes, after the rigid DOFs.
    generalized_mass, generalized_stiffness : tuples or None
        The modes' mass (kg) and structural stiffness (N/m), n_modes x n_modes.
    mass_distribution : (points, masses) tuples or None
        Point masses (m, kg) read from a file: the modes' gravitational restoring and mass.
    """

    mesh: Path | ShapeSpec
    mass: float | str | None = None
    center_of_mass: Vector3 | None = None
    rotation_center: Vector3 | None = None
    inertia: tuple[Vector3, Vector3, Vector3] | None = None
    radii_of_gyration: Vector3 | None = None
    dofs: tuple[str, ...] = DOF_NAMES
    free_floating: bool = True
    external_mass: tuple[tuple[float, ...], ...] | None = None
    external_damping: tuple[tuple[float, ...], ...] | None = None
    external_stiffness: tuple[tuple[float, ...], ...] | None = None
    translation: Vector3 = (0.0, 0.0, 0.0)
    lid: Path | None = None
    mesh_check: str = "error"
    name: str | None = None
    modes: tuple[ModeSpec, ...] = ()
    generalized_mass: tuple[tuple[float, ...], ...] | None = None
    generalized_stiffness: tuple[tuple[float, ...], ...] | None = None
    mass_distribution: tuple | None = None

    @property
    def effective_rotation_center(self) -> Vector3:
        """The rotation centre (m): as given, else the centre of mass, else the origin."""
        if self.rotation_center is not None:
            return self.rotation_center
        if self.center_of_mass is not None:
            return self.center_of_mass
        return (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class Waves:
    """Frequencies and directions of the sweep.

    Attributes
    ----------
    omega : tuple of float
        Angular frequencies (rad/s), distinct, >= 0 (0 and inf allowed), in the order given.
    directions : tuple of float
        Directions the waves travel to (rad; the case file gives degrees).
    length_scale : float
        The length a (m) of the dimensionless outputs, nu = omega^2 a / g.
    length_scale_given : bool
        Whether the case file set ``length_scale`` (otherwise a mesh file's ULEN may set it).
    """

    omega: tuple[float, ...]
    directions: tuple[float, ...] = (0.0,)
    length_scale: float = 1.0
    length_scale_given: bool = True


@dataclass(frozen=True)
class Output:
    """What to write, and where.

    Attributes
    ----------
    directory : pathlib.Path
        Output directory (relative paths in the case file are relative to the case file).
    formats : tuple of str
        Among ``"netcdf"``, ``"wamit"``, ``"csv"``.
    plots : bool
        Whether to draw plots.
    hull_pressure : tuple of str
        Where the hull's panel pressures go: among ``"vtu"`` (ParaView files, one per
        frequency), ``"vtu_time"`` (a time series over one period of each frequency) and
        ``"netcdf"`` (the results file); empty: not computed.
    """

    directory: Path = Path("results")
    formats: tuple[str, ...] = ("netcdf",)
    plots: bool = False
    hull_pressure: tuple[str, ...] = ()
