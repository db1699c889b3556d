"""File input and output.

Mesh files (WAMIT ``.gdf``, Nemoh ``.dat``, HAMS ``.pnl``): use
:func:`wavebody.io.meshes.read_mesh` and :func:`wavebody.io.meshes.write_mesh`, which choose the
format from the file extension; every mesh reader returns a :class:`wavebody.io.meshfile.MeshFile`.
"""
