"""What ``wavebody run`` writes of the wave field: the hull pressures as ParaView files and the
pictures of the free surface and the run-up (:mod:`wavebody.io.results.vtu`,
:mod:`wavebody.plots.field`)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from wavebody.mesh.mesh import Mesh

__all__ = ["hull_pressure_files", "field_plots", "panel_mesh", "PANEL_VARIABLES", "MAX_PICTURES"]

#: The dataset's hull-pressure entries (left out of the results file unless it is asked for).
PANEL_VARIABLES = ("panel_corners", "panel_pressure", "panel_pressure_diffraction", "panel_pressure_radiation",
                   "panel_center", "panel", "corner")
#: At most this many frequencies get pictures (spread over the sweep): a long sweep would
#: otherwise fill the folder.
MAX_PICTURES = 6


def panel_mesh(ds) -> Mesh:
    """The hull as solved, from the dataset's ``panel_corners`` (its panels in the dataset's order)."""
    corners = np.asarray(ds["panel_corners"].values, dtype=float)
    vertices, faces = np.unique(corners.reshape(-1, 3), axis=0, return_inverse=True)
    return Mesh(vertices, faces.reshape(-1, 4), name="hull")


def hull_pressure_files(ds, folder: Path, kinds: tuple[str, ...] = ("vtu",)) -> list[Path]:
    """The panel pressures in ``folder``: with ``"vtu"`` one ``.vtu`` per frequency and a ``.pvd``
    collection (the total pressure and the fixed body's, incident and diffracted waves, per
    heading; the radiation pressure per DOF, per unit velocity); with ``"vtu_time"`` the
    instantaneous total pressures over one period of each frequency (24 steps, a ``.pvd`` each)."""
    from wavebody.io.results.vtu import write_hull_pressure, write_hull_pressure_time_series

    mesh = panel_mesh(ds)
    pressures = {}
    for j, beta in enumerate(ds["wave_direction"].values):
        tag = f"beta{np.degrees(beta):g}".replace("-", "m").replace(".", "p")
        pressures[f"pressure_{tag}"] = ds["panel_pressure"].values[:, j]
        pressures[f"pressure_diffraction_{tag}"] = ds["panel_pressure_diffraction"].values[:, j]
    for j, dof in enumerate(ds["radiating_dof"].values):
        pressures[f"pressure_radiation_{dof}"] = ds["panel_pressure_radiation"].values[:, j]
    regular = np.isfinite(ds["omega"].values) & (ds["omega"].values > 0)
    keep = {name: np.where(regular[:, None], np.nan_to_num(v), 0.0) for name, v in pressures.items()}
    written: list[Path] = []
    if "vtu" in kinds:
        written += write_hull_pressure(folder, mesh, keep, ds["omega"].values, point_data=True)
    if "vtu_time" in kinds:
        totals = {name: v for name, v in keep.items() if not name.startswith(("pressure_diffraction",
                                                                              "pressure_radiation"))}
        for i in np.flatnonzero(regular):
            written += write_hull_pressure_time_series(folder, mesh, totals, ds["omega"].values, index=int(i),
                                                       stem=f"hull_pressure_time_{i:03d}", point_data=True)
    return written


def _picture_frequencies(ds) -> list[int]:
    w = ds["omega"].values
    regular = np.flatnonzero(np.isfinite(w) & (w > 0))
    if regular.size <= MAX_PICTURES:
        return regular.tolist()
    return regular[np.unique(np.linspace(0, regular.size - 1, MAX_PICTURES).round().astype(int))].tolist()


def field_plots(ds, meshes: list[Mesh], folder: Path, prefix: str, png) -> list[Path]:
    """The free-surface maps (amplitude and snapshot), an animation over one period at the
    middle of the pictured frequencies, and the run-up's polar plots, for the first heading.
    ``png(path, draw)`` saves a figure drawn by ``draw(path)``."""
    from wavebody.plots.common import save_figure
    from wavebody.plots.field import animate_free_surface, plot_free_surface, plot_runup

    written: list[Path] = []
    picked = _picture_frequencies(ds)
    beta = float(ds["wave_direction"].values[0])
    grid = "field_grid" in ds.attrs and "free_surface_elevation" in ds and float(ds.attrs.get("field_grid_z", 0.0)) == 0
    for i in picked:
        w = float(ds["omega"].values[i])
        if grid:
            written.append(png(folder / f"{prefix}free_surface_{i:03d}.png", lambda p, w=w: save_figure(
                plot_free_surface(ds, omega=w, wave_direction=beta, meshes=meshes), p)))
        if "runup" in ds:
            written.append(png(folder / f"{prefix}runup_{i:03d}.png", lambda p, w=w: save_figure(
                plot_runup(ds, omega=w, wave_direction=beta, meshes=meshes, largest=ds.sizes["wave_direction"] > 1),
                p)))
    if grid and picked:
        w = float(ds["omega"].values[picked[len(picked) // 2]])
        written.append(animate_free_surface(ds, folder / f"{prefix}free_surface.gif", omega=w, wave_direction=beta,
                                            meshes=meshes))
    return written
