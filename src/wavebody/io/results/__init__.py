"""Results files.

- :mod:`wavebody.io.results.netcdf`: a results dataset as a netCDF-4 file
  (:func:`~wavebody.io.results.netcdf.write_results`,
  :func:`~wavebody.io.results.netcdf.read_results`);
- :mod:`wavebody.io.results.wamit`: WAMIT numeric output ``.1 .2 .3 .3fk .3sc .4 .hst``, written
  and read;
- :mod:`wavebody.io.results.csv_tables`: Garrison's dimensionless tables, one row per frequency
  and heading.
- :mod:`wavebody.io.results.vtu`: the hull pressures as VTK ``.vtu`` files and ParaView ``.pvd``
  collections, per frequency or over one period.
"""
