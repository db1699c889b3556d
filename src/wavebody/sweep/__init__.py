"""Frequency sweeps solved in parts: resumable (:mod:`~wavebody.sweep.store`), in parallel on
local processes or a dask.distributed cluster (:mod:`~wavebody.sweep.runner`,
:mod:`~wavebody.sweep.distributed`), and put back together exactly
(:mod:`~wavebody.sweep.combine`).

Layer: above the solver and the io package (the store writes through its atomic writer), below
the command line.
"""
