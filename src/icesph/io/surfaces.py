"""The surfaces of mesh bodies (a hull, meshed bearings) beside the particle snapshots, so ParaView shows the
body as a surface: ``bodies.xdmf`` (File > Open, "Xdmf3 Reader", with ``particles.xdmf``) indexes
``surfaces/surf_<step>.h5``, one per snapshot, each with a group per body holding its triangles
(``faces`` (m, 3)) and its vertices moved with the body (``vertices`` (k, 3) [m], the prescribed
displacement at the snapshot's time: bodies translate rigidly). Written like the snapshots: temporary
file, fsync, rename, and the index rewritten atomically."""

from __future__ import annotations

from pathlib import Path

import h5py
import numpy as np

from .atomic import atomic_write_h5, atomic_write_text

__all__ = ["SurfaceWriter"]


class SurfaceWriter:
    """``surfaces``: {body name: (vertices (k, 3) at t = 0, faces (m, 3), Body)}."""

    def __init__(self, out_dir: str | Path, surfaces: dict):
        self.out_dir = Path(out_dir)
        self.folder = self.out_dir / "surfaces"
        self.surfaces = surfaces
        self.entries: list[tuple[float, str]] = []
        if surfaces:
            self.folder.mkdir(parents=True, exist_ok=True)

    def adopt_existing(self, last_step: int) -> None:
        """For a resumed run: drop what was written after ``last_step`` and index the rest."""
        self.entries = []
        if not self.surfaces:
            return
        for f in self.folder.glob(".surf_*"):
            f.unlink()
        for f in sorted(self.folder.glob("surf_*.h5")):
            if int(f.stem.split("_")[1]) > last_step:
                f.unlink()
                continue
            with h5py.File(f, "r") as h:
                self.entries.append((float(h.attrs["time"]), f.name))
        self._write_xdmf()

    def write(self, step: int, time: float) -> Path | None:
        if not self.surfaces:
            return None
        name = f"surf_{step:09d}.h5"
        path = self.folder / name
        def fill(f):
            f.attrs["time"] = time
            for body_name, (vertices, faces, body) in self.surfaces.items():
                g = f.create_group(body_name)
                g.create_dataset("vertices", data=np.asarray(vertices, float) + body.displacement_at(time))
                g.create_dataset("faces", data=np.asarray(faces, dtype=np.int32))

        atomic_write_h5(path, fill)
        self.entries.append((time, name))
        self._write_xdmf()
        return path

    def _write_xdmf(self) -> None:
        steps = []
        for time, name in self.entries:
            ref = f"surfaces/{name}"
            grids = []
            for body_name, (vertices, faces, _) in self.surfaces.items():
                k, m = len(vertices), len(faces)
                grids.append(
                    f'      <Grid Name="{body_name}" GridType="Uniform">\n'
                    f'        <Topology TopologyType="Triangle" NumberOfElements="{m}">\n'
                    f'          <DataItem Dimensions="{m} 3" NumberType="Int" Precision="4" Format="HDF">'
                    f'{ref}:/{body_name}/faces</DataItem>\n        </Topology>\n'
                    f'        <Geometry GeometryType="XYZ">\n'
                    f'          <DataItem Dimensions="{k} 3" NumberType="Float" Precision="8" Format="HDF">'
                    f'{ref}:/{body_name}/vertices</DataItem>\n        </Geometry>\n      </Grid>')
            steps.append(f'    <Grid Name="bodies" GridType="Collection" CollectionType="Spatial">\n'
                         f'      <Time Value="{time!r}"/>\n' + "\n".join(grids) + "\n    </Grid>")
        text = ('<?xml version="1.0" ?>\n<Xdmf Version="3.0">\n  <Domain>\n'
                '  <Grid Name="series" GridType="Collection" CollectionType="Temporal">\n'
                + "\n".join(steps) + "\n  </Grid>\n  </Domain>\n</Xdmf>\n")
        atomic_write_text(self.out_dir / "bodies.xdmf", text)
