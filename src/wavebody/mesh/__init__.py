"""Panel meshes: the frozen :class:`Mesh`, clipping at the free surface and built-in shapes."""

from wavebody.mesh.mesh import Mesh

__all__ = ["Mesh"]
