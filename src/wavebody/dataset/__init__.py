"""The output dataset: the one schema table, the builder and the validator.

This is the only layer that turns the solver's plain arrays into an :class:`xarray.Dataset`.

Example
-------
>>> from wavebody.dataset import SCHEMA, schema_entry
>>> schema_entry("added_mass").dims
('omega', 'influenced_dof', 'radiating_dof')
"""

from wavebody.dataset.builder import build_dataset, netcdf_safe_attrs
from wavebody.dataset.schema import SCHEMA, SchemaEntry, schema_entry, validate_dataset

__all__ = ["SCHEMA", "SchemaEntry", "build_dataset", "netcdf_safe_attrs", "schema_entry", "validate_dataset"]
