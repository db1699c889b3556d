"""wavebody: linear wave interaction with large floating and submerged bodies (panel method).

The front door: ``import wavebody as wb``, then :class:`wb.FloatingBody <wavebody.floating_body.FloatingBody>`,
:func:`wb.solve <wavebody.api.solve>`, :func:`wb.read_mesh`, :func:`wb.write_mesh`, ``wb.shapes``
(sphere, vertical_cylinder, box), :class:`wb.Connection <wavebody.bodies.Connection>` (between
bodies solved together), :class:`wb.TabulatedMode <wavebody.modes.TabulatedMode>` and
:class:`wb.FunctionMode <wavebody.modes.FunctionMode>` (generalized modes), :func:`wb.read_results`,
:func:`wb.write_results`, :class:`wb.SolverOptions` and :class:`wb.InputError`. The names are
imported when first used, so that ``import wavebody`` stays light (no xarray, no numba).

Importing the package has no side effects. The compiled kernels are cached in the user's cache
directory (see :mod:`wavebody._numba`); a sweep (:func:`wavebody.sweep.runner.run_sweep`, hence
``wavebody run``) runs with ``OMP_WAIT_POLICY=PASSIVE`` unless the environment sets it (see
:func:`wavebody._numba.passive_openmp`).
"""

__version__ = "0.1.0"

# name -> (module, attribute; None for the module itself), imported on first use
_EXPORTS = {
    "FloatingBody": ("wavebody.floating_body", "FloatingBody"),
    "Connection": ("wavebody.bodies", "Connection"),
    "Field": ("wavebody.field", "Field"),
    "TabulatedMode": ("wavebody.modes", "TabulatedMode"),
    "FunctionMode": ("wavebody.modes", "FunctionMode"),
    "solve": ("wavebody.api", "solve"),
    "read_mesh": ("wavebody.io.mesh", "read_mesh"),
    "write_mesh": ("wavebody.io.mesh", "write_mesh"),
    "shapes": ("wavebody.mesh.shapes", None),
    "read_results": ("wavebody.io.results.netcdf", "read_results"),
    "write_results": ("wavebody.io.results.netcdf", "write_results"),
    "SolverOptions": ("wavebody.options", "SolverOptions"),
    "InputError": ("wavebody.errors", "InputError"),
}
__all__ = sorted(_EXPORTS)


def __getattr__(name: str):
    if name not in _EXPORTS:
        raise AttributeError(f"module 'wavebody' has no attribute {name!r}")
    import importlib

    module, attribute = _EXPORTS[name]
    value = importlib.import_module(module)
    return value if attribute is None else getattr(value, attribute)


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_EXPORTS))
