"""Rigid bodies and walls: shapes that are filled with dummy particles, and their prescribed motion.

A body is separate from the ice: its particles carry the body's velocity, take their stress from the ice
by Eq. 9 (:mod:`icesph.boundaries.dummy`), and the ice force on them (Eq. 10) is summed per body
(:mod:`icesph.bodies.forces`). The package's names are imported on first use, so that the parametric
hull's keys (:mod:`icesph.bodies.hull`), which a case file names, load without Warp.
"""

from .._lazy import lazy_exports

#: the names of the package by the module that defines them
_EXPORTS = {"Box": "shapes", "Disc": "shapes", "Polygon": "shapes", "shape_particles": "shapes",
            "shell_particles": "shapes", "shape_normals": "shapes", "TriangleMesh": "mesh", "load_mesh": "mesh",
            "body_motion_kernel": "motion",
            "shape_from_config": "from_config", "add_bodies": "from_config"}

__all__ = list(_EXPORTS)

__getattr__, __dir__ = lazy_exports(globals(), _EXPORTS)
