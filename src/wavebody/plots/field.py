"""The wave field around the bodies: free-surface elevation maps (:func:`plot_free_surface`), their
animation over one period (:func:`animate_free_surface`) and the run-up along the waterlines
(:func:`plot_runup`).

The elevations are complex amplitudes per metre of incident wave amplitude A (m/m), of
Re[eta exp(-i omega t)]; the maps read the grid of field points of the results dataset
(``field_grid`` = [nx, ny]: the first nx * ny points, x fastest). Points inside a body have NaN
and are drawn grey. The bodies' waterlines (each mesh's boundary edges on z = 0) are drawn on top
and an arrow shows the direction the waves travel to.

Example
-------
A plane wave along +x (per metre of amplitude) on a 21 x 17 grid, x fastest as the solver orders
the grid's points:

>>> import numpy as np
>>> import xarray as xr
>>> from wavebody.plots.common import save_figure
>>> from wavebody.plots.field import animate_free_surface, plot_free_surface
>>> gx, gy = np.meshgrid(np.linspace(-5.0, 5.0, 21), np.linspace(-4.0, 4.0, 17))
>>> eta = np.exp(1j * 1.5**2 / 9.81 * gx.ravel())[None, None, :]
>>> ds = xr.Dataset({"free_surface_elevation": (("omega", "wave_direction", "field_point"), eta)},
...                 coords={"omega": [1.5], "period": ("omega", [2 * np.pi / 1.5]), "wave_direction": [0.0],
...                         "field_x": ("field_point", gx.ravel()), "field_y": ("field_point", gy.ravel())},
...                 attrs={"field_grid": [21, 17]})
>>> save_figure(plot_free_surface(ds, omega=1.5), "eta.png")
PosixPath('eta.png')
>>> animate_free_surface(ds, "eta.gif", omega=1.5, n_frames=4, dpi=30)
PosixPath('eta.gif')
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import xarray as xr

from wavebody.errors import InputError
from wavebody.io._atomic import atomic_replace
from wavebody.plots import _field_data as fd
from wavebody.plots.common import footnote

__all__ = ["plot_free_surface", "animate_free_surface", "plot_runup"]

_AMPLITUDE_CMAP = "viridis"
_SNAPSHOT_CMAP = "RdBu_r"
_INSIDE_COLOR = "0.78"  # grey where a point lies inside a body (NaN)
_WATERLINE_COLOR = "k"
_ARROW_COLOR = "k"
TIME_NOTE = ("\u03b7(t) = Re[\u03b7 exp(-i\u03c9t)] per metre of incident wave amplitude A,\n"
             "phase relative to the incident crest at the origin at t = 0; grey: inside a body")
_VARIABLE_NAMES = {"free_surface_elevation": "free-surface elevation",
                   "incident_elevation": "incident wave elevation"}


def _describe(ds: xr.Dataset, i: int, j: int) -> str:
    """'T = 4.19 s (omega = 1.5 rad/s), beta = 30 deg' of the selected frequency and heading."""
    omega = float(ds["omega"].values[i])
    period = float(ds["period"].values[i]) if "period" in ds.variables else (
        2.0 * np.pi / omega if omega > 0 else np.inf)
    beta = np.degrees(float(ds["wave_direction"].values[j]))
    return f"T = {period:.3g} s (\u03c9 = {omega:.3g} rad/s), \u03b2 = {beta:.4g}\u00b0"


def _cmap(name: str):
    from matplotlib import colormaps

    return colormaps[name].with_extremes(bad=_INSIDE_COLOR)


def _draw_waterlines(ax, meshes: fd.Meshes) -> None:
    """Each mesh's waterline as one line collection (label: the mesh's name)."""
    from matplotlib.collections import LineCollection

    for name, segments in fd.waterlines(meshes):
        if len(segments):
            ax.add_collection(LineCollection(segments, colors=_WATERLINE_COLOR, linewidths=1.6, zorder=3,
                                             label=f"waterline {name}".strip()))


def _draw_direction(ax, x: np.ndarray, y: np.ndarray, beta: float) -> None:
    """An arrow along the wave direction near the lower-left corner of the grid, labelled 'waves'."""
    lx, ly = float(np.ptp(x)) or 1.0, float(np.ptp(y)) or 1.0
    size = 0.12 * min(lx, ly)
    centre = np.array([x.min() + 0.14 * lx, y.min() + 0.14 * ly])
    d = 0.5 * size * np.array([np.cos(beta), np.sin(beta)])
    ax.annotate("", xy=tuple(centre + d), xytext=tuple(centre - d), zorder=4,
                arrowprops={"arrowstyle": "-|>", "color": _ARROW_COLOR, "lw": 1.8, "mutation_scale": 14})
    ax.annotate(f"waves, \u03b2 = {np.degrees(beta):.4g}\u00b0", xy=tuple(centre), xytext=(0, -14),
                textcoords="offset points", ha="center", va="top", fontsize="small", color=_ARROW_COLOR, zorder=4)


def _map_axes(ax, x: np.ndarray, y: np.ndarray, values: np.ndarray, *, cmap: str, vmin: float, vmax: float,
              label: str, meshes: fd.Meshes, beta: float):
    """One map: a masked pcolormesh (NaN grey), the waterlines, the direction arrow and a colour bar."""
    mesh = ax.pcolormesh(x, y, np.ma.masked_invalid(values), shading="nearest", cmap=_cmap(cmap), vmin=vmin,
                         vmax=vmax, zorder=1)
    _draw_waterlines(ax, meshes)
    _draw_direction(ax, x, y, beta)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_aspect("equal")
    dx = 0.5 * (x[1] - x[0]) if x.size > 1 else 0.5
    dy = 0.5 * (y[1] - y[0]) if y.size > 1 else 0.5
    ax.set_xlim(x.min() - abs(dx), x.max() + abs(dx))
    ax.set_ylim(y.min() - abs(dy), y.max() + abs(dy))
    colorbar = ax.figure.colorbar(mesh, ax=ax, shrink=0.9)
    colorbar.set_label(label)
    return mesh


def _limit(values: np.ndarray) -> float:
    """The largest finite |value| (1 when there is none: an all-NaN or all-zero map)."""
    finite = np.abs(values[np.isfinite(values)])
    peak = float(finite.max()) if finite.size else 0.0
    return peak if peak > 0.0 else 1.0


def _figure_size(x: np.ndarray, y: np.ndarray, ncols: int) -> tuple[float, float]:
    ratio = (float(np.ptp(y)) or 1.0) / (float(np.ptp(x)) or 1.0)
    width = 6.4 * ncols
    return width, float(np.clip(width / ncols * ratio * 0.95 + 1.4, 3.0, 12.0))


def plot_free_surface(ds: xr.Dataset, *, omega: float | None = None, wave_direction: float | None = 0.0,
                      meshes: fd.Meshes = None, variable: str = "free_surface_elevation", title: str | None = None):
    """Map of the free-surface elevation on the grid of field points: amplitude and a snapshot.

    Parameters
    ----------
    ds : xarray.Dataset
        Results with ``variable`` (omega, wave_direction, field_point) and the grid attribute
        ``field_grid`` = [nx, ny] (coordinates ``field_x``, ``field_y`` in m).
    omega : float, optional
        Frequency (rad/s), the nearest available; may be left out when there is one.
    wave_direction : float, optional
        Heading (rad, direction the waves travel to), the nearest available; None when there is one.
    meshes : Mesh, sequence of Mesh or mapping name -> Mesh, optional
        The bodies' hull meshes, whose waterlines (boundary edges on z = 0) are drawn.
    variable : str
        ``"free_surface_elevation"`` (total) or ``"incident_elevation"``.
    title : str, optional
        Figure title; by default the variable, period, frequency and heading.

    Returns
    -------
    matplotlib.figure.Figure
        Left: |eta| / A (m/m), from 0; right: Re[eta] / A at t = 0 (m/m), colour limits
        +-max |eta|. Equal aspect, x and y in m; NaN points (inside bodies) masked and grey.
    """
    from matplotlib.figure import Figure

    i, j = fd.selection(ds, omega, wave_direction)
    x, y = fd.grid(ds)
    eta = fd.grid_values(ds, variable, i, j)
    beta = float(ds["wave_direction"].values[j])
    peak = _limit(eta)
    fig = Figure(figsize=_figure_size(x, y, 2), layout="constrained")
    ax_a, ax_s = fig.subplots(1, 2, sharex=True, sharey=True)
    _map_axes(ax_a, x, y, np.abs(eta), cmap=_AMPLITUDE_CMAP, vmin=0.0, vmax=peak, label="|\u03b7| / A (m/m)",
              meshes=meshes, beta=beta)
    ax_a.set_title("amplitude")
    _map_axes(ax_s, x, y, eta.real, cmap=_SNAPSHOT_CMAP, vmin=-peak, vmax=peak,
              label="Re[\u03b7] / A at t = 0 (m/m)", meshes=meshes, beta=beta)
    ax_s.set_title("snapshot at t = 0")
    what = _VARIABLE_NAMES.get(variable, variable)
    fig.suptitle(title or f"{what[0].upper()}{what[1:]}, {_describe(ds, i, j)}")
    footnote(fig, TIME_NOTE)
    return fig


def animate_free_surface(ds: xr.Dataset, path: str | os.PathLike[str], *, omega: float | None = None,
                         wave_direction: float | None = 0.0, meshes: fd.Meshes = None,
                         variable: str = "free_surface_elevation", n_frames: int = 24, fps: float = 12.0,
                         dpi: int = 100, title: str | None = None) -> Path:
    """Animate Re[eta exp(-i omega t)] / A over one period and write it as a GIF (or MP4).

    Frame k is at t = k T / n_frames, T = 2 pi / omega (the frame at t = T would repeat t = 0), so
    that the animation loops smoothly. The colour limits stay at +-max |eta| (m/m) throughout.

    Parameters
    ----------
    ds : xarray.Dataset
        As for :func:`plot_free_surface`.
    path : path-like
        ``.gif`` (matplotlib's Pillow writer) or ``.mp4`` (needs ffmpeg on the PATH). Written
        through a temporary file: a failed write leaves no partial file.
    omega, wave_direction, meshes, variable, title
        As for :func:`plot_free_surface`; omega must be finite and > 0.
    n_frames : int
        Frames over the period (>= 2).
    fps : float
        Frames per second of the file.
    dpi : int
        Resolution of the frames.

    Returns
    -------
    pathlib.Path
        The file written.

    Raises
    ------
    InputError
        For another extension, an MP4 without ffmpeg, a frequency of 0 or inf, or n_frames < 2.
    """
    from matplotlib import animation
    from matplotlib.figure import Figure

    path = Path(path)
    suffix = path.suffix.lower()
    if suffix == ".gif":
        def make_writer():
            return animation.PillowWriter(fps=fps)
    elif suffix == ".mp4":
        if not animation.writers.is_available("ffmpeg"):
            raise InputError(f"{path}: writing an MP4 animation needs ffmpeg, which is not installed (not on the "
                             "PATH); install ffmpeg or write a .gif instead")

        def make_writer():
            return animation.FFMpegWriter(fps=fps)
    else:
        raise InputError(f"{path}: an animation is written as .gif or .mp4, not {suffix or 'a file without extension'}")
    if isinstance(n_frames, bool) or not isinstance(n_frames, int | np.integer) or n_frames < 2:
        raise InputError(f"n_frames = {n_frames!r}: expected an integer >= 2")
    i, j = fd.selection(ds, omega, wave_direction)
    w = float(ds["omega"].values[i])
    if not (np.isfinite(w) and w > 0.0):
        raise InputError(f"omega = {w}: an animation over one period needs a finite frequency > 0 rad/s")
    x, y = fd.grid(ds)
    eta = fd.grid_values(ds, variable, i, j)
    beta = float(ds["wave_direction"].values[j])
    peak = _limit(eta)
    period = 2.0 * np.pi / w
    fig = Figure(figsize=_figure_size(x, y, 1), layout="constrained")
    ax = fig.subplots()
    quad = _map_axes(ax, x, y, eta.real, cmap=_SNAPSHOT_CMAP, vmin=-peak, vmax=peak,
                     label="Re[\u03b7 exp(-i\u03c9t)] / A (m/m)", meshes=meshes, beta=beta)
    what = _VARIABLE_NAMES.get(variable, variable)
    fig.suptitle(title or f"{what[0].upper()}{what[1:]}, {_describe(ds, i, j)}")
    footnote(fig, TIME_NOTE)

    def write(tmp: Path) -> None:
        writer = make_writer()
        with writer.saving(fig, str(tmp), dpi):
            for k in range(int(n_frames)):
                t = k * period / int(n_frames)
                quad.set_array(np.ma.masked_invalid((eta * np.exp(-1j * w * t)).real).ravel())
                ax.set_title(f"t = {t:.3g} s (t/T = {k / int(n_frames):.3f})")
                writer.grab_frame()

    atomic_replace(path, write, suffix=suffix)
    return path


def plot_runup(ds: xr.Dataset, *, omega: float | None = None, wave_direction: float | None = 0.0,
               meshes: fd.Meshes = None, largest: bool = False, title: str | None = None):
    """Polar plot of the run-up amplitude |runup| / A along each body's waterline.

    Each waterline point is placed at its polar angle about its body's waterplane centroid (from
    the body's mesh when given, else the mean of its waterline points), with radius |runup| / A
    (m/m): the elevation of the water relative to the body's motion, per metre of incident wave
    amplitude. One polar axes per body.

    Parameters
    ----------
    ds : xarray.Dataset
        Results with ``runup`` (omega, wave_direction, waterline_point) and the coordinates
        ``waterline_x``, ``waterline_y`` (m) and, with several bodies, ``waterline_body``.
    omega : float, optional
        Frequency (rad/s), the nearest available; may be left out when there is one.
    wave_direction : float, optional
        Heading (rad), the nearest available; None when there is one.
    meshes : Mesh, sequence of Mesh or mapping name -> Mesh, optional
        Hull meshes, matched to the bodies by name (or the only mesh to the only body); their
        waterplane centroids are the poles.
    largest : bool
        Also draw, dashed, the largest |runup| / A over all headings at each point.
    title : str, optional
        Figure title.

    Returns
    -------
    matplotlib.figure.Figure
        Polar axes (angle in degrees from +x towards +y): the run-up at the chosen heading and, with
        ``largest``, the envelope over headings; a grey radial line marks the side the waves come
        from (angle beta + 180 degrees).
    """
    from matplotlib.figure import Figure

    runup = fd.field_variable(ds, "runup")
    i, j = fd.selection(ds, omega, wave_direction)
    values = np.abs(np.asarray(runup.values[i], dtype=complex))  # (wave_direction, waterline_point)
    xs = np.asarray(ds["waterline_x"].values, dtype=float)
    ys = np.asarray(ds["waterline_y"].values, dtype=float)
    beta = float(ds["wave_direction"].values[j])
    bodies = fd.waterline_bodies(ds)
    fig = Figure(figsize=(max(6.4, 5.0 * len(bodies)), 6.6), layout="constrained")
    axes = fig.subplots(1, len(bodies), subplot_kw={"projection": "polar"}, squeeze=False)[0]
    for ax, body in zip(axes, bodies):
        points = fd.body_points(ds, body)
        mesh = fd.body_mesh(meshes, body, len(bodies))
        centre = fd.waterplane_centroid(fd.waterlines(mesh)[0][1]) if mesh is not None else None
        if centre is None:
            centre = np.array([np.nanmean(xs[points]), np.nanmean(ys[points])])
        theta = np.arctan2(ys[points] - centre[1], xs[points] - centre[0])
        order = np.argsort(theta)
        closed = np.append(order, order[:1])  # the curve goes all the way round
        angle = np.append(theta[order], theta[order[0]] + 2.0 * np.pi)
        ax.plot(angle, values[j, points][closed], color="C0", linewidth=1.8,
                label=f"\u03b2 = {np.degrees(beta):.4g}\u00b0")
        top = np.nanmax(values[j, points]) if np.isfinite(values[j, points]).any() else 1.0
        if largest:
            envelope = np.nanmax(values[:, points], axis=0) if np.isfinite(values[:, points]).any() else \
                np.full(points.size, np.nan)
            ax.plot(angle, envelope[closed], color="C1", linestyle="--", linewidth=1.4,
                    label="largest over headings")
            if np.isfinite(envelope).any():
                top = max(top, float(np.nanmax(envelope)))
        top = float(top) if np.isfinite(top) and top > 0 else 1.0
        ax.plot([beta + np.pi, beta + np.pi], [0.0, 1.05 * top], color="0.5", linewidth=1.0, linestyle=":",
                label="waves come from")
        ax.set_rlim(0.0, 1.1 * top)
        ax.set_title(f"{body}: |run-up| / A (m/m)" if len(bodies) > 1 or body != "body" else
                     "|run-up| / A (m/m)", fontsize="medium", pad=16)
        ax.legend(fontsize="small", loc="upper center", bbox_to_anchor=(0.5, -0.08), ncols=1)
    fig.suptitle(title or f"Run-up along the waterline\n{_describe(ds, i, j)}")
    footnote(fig, "angle: of the waterline point about the waterplane centroid, from +x towards +y\n"
                  "run-up: water elevation relative to the body's motion, per metre of wave amplitude")
    return fig
