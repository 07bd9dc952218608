"""The bow in 3D, as the model-test photographs show it (``breaking_bow.png``): the bow's region at a
snapshot, seen in perspective from below (the underwater camera: the pieces turned down and sliding along
the bottom) and from the side (the bow riding up the sheet and the channel opening along it), the ice
coloured by its accumulated plastic strain (pale blue-grey intact, through yellow and red to black at the
fully softened strain: the cracks), the
hull drawn as its surface (below the waterline in the red of a model's bottom paint, above it grey).

Drawn with matplotlib's 3D axes (headless, Agg). matplotlib sorts the polygons of one collection by their
depth (the painter's algorithm), but not the polygons of two collections against each other, so the hull's
triangles and the ice's particles go into one collection: each ice particle a square one spacing wide,
facing the camera, so that the intact sheet closes into a surface. Particles inside the ice (all eighteen
lattice neighbours within 1.5 spacings still there) are hidden by those around them and are left out.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

__all__ = ["VIEWS", "bow_region", "bow_figure", "plot_bow_3d"]

#: (title, elevation, azimuth) [deg] of the two views (matplotlib's view_init: the eye's direction from the
#: scene, azimuth from +x towards +y): from below, ahead and to port; from port, ahead and a little above
VIEWS = (("from below, ahead and to port", -28.0, 35.0), ("from the side (port), a little above", 12.0, 70.0))

def _ice_colours():
    from matplotlib.colors import LinearSegmentedColormap

    # intact ice the pale blue-grey of a model basin's ice, through yellow and red to black where fully softened
    return LinearSegmentedColormap.from_list("ice_strain", ["#d3e4ee", "#f1d36b", "#e3712f", "#9b2115", "#140606"])


#: the plastic strain's colours: intact ice pale blue-grey, cracks black
ICE = _ice_colours()

#: at most this many ice squares a view (more are thinned by a stride, and the title says so)
MAX_ICE = 150_000


def bow_region(cfg, time: float) -> tuple[np.ndarray, np.ndarray]:
    """(lo, hi) [m] of the box drawn at ``time``: from 1.25 bow lengths aft of the stem to 0.4 ahead of it,
    a beam either side of the course, from just under the keel to the deck."""
    s = cfg.setup
    stem = -s.start_gap + s.speed * time
    level, ship = cfg.water.level, s.ship
    lo = np.array([stem - 1.25 * ship.bow_length, -ship.beam, level - ship.draft - 0.5 * cfg.numerics.spacing])
    hi = np.array([stem + 0.4 * ship.bow_length, ship.beam, level + 0.35 * ship.draft])
    return lo, hi


def _read(snapshot):
    import h5py

    with h5py.File(snapshot, "r") as f:
        return (f["position"][...], f["plastic_strain"][...], f["body"][...], float(f.attrs["time"]))


def _eye(elev: float, azim: float) -> np.ndarray:
    e, a = math.radians(elev), math.radians(azim)
    return np.array([math.cos(e) * math.cos(a), math.cos(e) * math.sin(a), math.sin(e)])


def bow_figure(snapshot, cfg):
    """The figure (two 3D axes, :data:`VIEWS`) for one snapshot file, and what it drew: ``ice`` (indices into the
    snapshot of the ice particles drawn), ``strain`` (their plastic strain), ``triangles`` (hull triangles drawn),
    ``time`` [s], ``stride`` (1 unless thinned)."""
    from matplotlib import cm, colors
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection
    from scipy.spatial import cKDTree

    from ...io.plots import plt
    from ...materials import material_from_config
    from .case import hull_surface

    x, eps, body, time = _read(snapshot)
    s, dx = cfg.setup, cfg.numerics.spacing
    lo, hi = bow_region(cfg, time)
    level = cfg.water.level
    inside = np.all((x >= lo) & (x <= hi), axis=1)
    ice = np.nonzero((body < 0) & inside)[0]
    if len(ice):  # leave out the particles that the ice around them hides
        near = (body < 0) & np.all((x >= lo - 2.0 * dx) & (x <= hi + 2.0 * dx), axis=1)
        around = cKDTree(x[near]).query_ball_point(x[ice], 1.5 * dx, return_length=True)
        ice = ice[around < 19]  # itself and its 18 lattice neighbours within 1.5 dx: inside the ice
    stride = max(1, math.ceil(len(ice) / MAX_ICE))
    ice = ice[::stride]
    hull = hull_surface(cfg)
    verts = hull.vertices + np.array([s.speed * time, 0.0, 0.0])  # towed at V along x since t = 0
    tri = verts[hull.faces]
    centre = tri.mean(axis=1)
    tri = tri[np.all((centre >= lo - [0, 0, np.inf]) & (centre <= hi + [0, 0, np.inf]), axis=1)]
    hi = np.maximum(hi, [hi[0], hi[1], float(tri[:, :, 2].max()) if len(tri) else hi[2]])
    normal = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    normal /= np.maximum(np.linalg.norm(normal, axis=1, keepdims=True), 1e-300)
    wet = tri[:, :, 2].mean(axis=1) < level
    paint = np.where(wet[:, None], np.array(colors.to_rgb("#a8443a")), np.array(colors.to_rgb("0.82")))

    softened = material_from_config(cfg.material).softened_strain
    strain = eps[ice]
    norm = colors.Normalize(0.0, max(1e-12, min(softened, float(strain.max()) if len(strain) else softened)))
    cmap = ICE
    ice_rgba = cmap(norm(strain))

    fig = plt.figure(figsize=(12, 9))
    span = hi - lo
    for k, (title, elev, azim) in enumerate(VIEWS):
        ax = fig.add_axes((0.0, 0.5 * (1 - k) + 0.01, 0.86, 0.47), projection="3d")
        ax.set_proj_type("persp", focal_length=0.35)
        ax.view_init(elev=elev, azim=azim)
        eye = _eye(elev, azim)
        right = np.cross([0.0, 0.0, 1.0], eye)
        right /= np.linalg.norm(right)
        up = np.cross(eye, right)
        r = 0.55 * dx  # half a square: the squares of neighbours just overlap
        corners = np.array([-right - up, right - up, right + up, -right + up]) * r
        squares = x[ice][:, None, :] + corners[None]
        light = 0.35 + 0.65 * np.abs(normal @ eye)  # a headlight: faces turned to the camera are bright
        face = np.concatenate([np.c_[paint * light[:, None], np.ones(len(tri))], ice_rgba])
        # one (n, 4, 3) array: each triangle a quad with its last corner twice. From a ragged list matplotlib
        # pads the triangles' fourth corner with uninitialised memory and autoscales on it (3.11), which can
        # read as inf (the limits are set below)
        quads = np.concatenate([np.concatenate([tri, tri[:, 2:3]], axis=1), squares]) if len(tri) else squares
        ax.add_collection3d(Poly3DCollection(quads.reshape(-1, 4, 3), facecolors=face, edgecolors="none",
                                             linewidths=0.0, antialiased=False))  # no seams between faces
        ax.set_xlim(lo[0], hi[0])
        ax.set_ylim(lo[1], hi[1])
        ax.set_zlim(lo[2], hi[2])
        ax.set_box_aspect(span, zoom=1.45)  # true proportions: a square particle is square on the picture
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        ax.set_zlabel("z [m]")
        fig.text(0.43, 0.5 * (1 - k) + 0.455, f"{title}, t = {time:.3g} s"
                 + (f" (every {stride}th ice particle)" if stride > 1 else ""), ha="center", fontsize=10)
        ax.tick_params(labelsize=7)
    bar = fig.add_axes((0.88, 0.2, 0.018, 0.6))
    fig.colorbar(cm.ScalarMappable(norm=norm, cmap=cmap), cax=bar,
                 label="accumulated plastic strain of the ice [-] (the hull: red below the waterline)")
    return fig, {"ice": ice, "strain": strain, "triangles": len(tri), "time": time, "stride": stride}


def plot_bow_3d(run_dir, cfg, snapshot=None, name: str = "breaking_bow.png") -> Path | None:
    """``breaking_bow.png`` in ``run_dir`` from its last snapshot (or ``snapshot``); None without one."""
    run_dir = Path(run_dir)
    if snapshot is None:
        snaps = sorted((run_dir / "snapshots").glob("snap_*.h5"))
        if not snaps:
            return None
        snapshot = snaps[-1]
    fig, _ = bow_figure(snapshot, cfg)
    path = run_dir / name
    fig.savefig(path, dpi=120)
    from ...io.plots import plt

    plt.close(fig)
    return path
