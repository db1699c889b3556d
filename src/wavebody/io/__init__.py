"""Readers and writers of panel-mesh files: WAMIT ``.gdf``, Nemoh ``.dat`` and HAMS ``.pnl``.

Use :func:`wavebody.io.meshes.read_mesh` and :func:`wavebody.io.meshes.write_mesh`, which choose
the format from the file extension; every reader returns a :class:`wavebody.io.meshfile.MeshFile`.
"""
