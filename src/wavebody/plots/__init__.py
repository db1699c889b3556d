"""Matplotlib figures of the results (imported lazily; matplotlib is an optional dependency).

:mod:`~wavebody.plots.coefficients` (added mass and damping), :mod:`~wavebody.plots.excitation`,
:mod:`~wavebody.plots.rao` return :class:`matplotlib.figure.Figure` objects built from a results
dataset; :func:`wavebody.plots.common.save_figure` writes one to PNG. :mod:`~wavebody.plots.mesh`
draws a mesh. :mod:`~wavebody.plots.field` maps the free-surface elevation around the bodies,
animates it over a period and draws the run-up along the waterlines.
"""
