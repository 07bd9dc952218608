"""Your own hull in the icebreaker cases (``[setup.ship] type = "mesh"``): a user's STL, made here from
``icesph hull`` with a changed beam and angles and then turned and scaled as a user's file comes (in mm, the
bow along +y, the origin at the aft end of the keel), is measured, placed, refused where it cannot be used,
and runs in the reduced case's quick variant with the same window, check and pictures.

References: the parametric hull with the same keys (its mesh's own hydrostatics and angles, icesph.bodies.hull,
checked against closed forms in tests/test_hull.py), and the placement the case states (stem at the waterline
``start_gap`` before the ice, keel at ``water.level - draft``, on the centreline).
"""

import tomllib

import numpy as np
import pytest
import tomli_w
import trimesh

from icesph.bodies import shape_particles
from icesph.bodies.hull import HullParameters, hull_mesh, hydrostatics
from icesph.bodies.mesh import rotation_matrix
from icesph.cases.icebreaker import case as icebreaker
from icesph.cases.registry import case_path
from icesph.config import load_case
from icesph.errors import CaseError
from icesph.resistance import ship_from_hull

#: the user's hull: the parametric one with a wider beam and other bow angles (so that an estimate taking the
#: default hull's angles, or its keys, is told apart)
KEYS = dict(beam=1.1, stem_angle_deg=30.0, entrance_angle_deg=35.0)
SHIP = {"type": "mesh", "file": "user_hull.stl", "scale": 0.001, "rotation_deg": [0.0, 0.0, -90.0], "draft": 0.34}


@pytest.fixture(scope="module")
def user_case(tmp_path_factory):
    """A folder with the user's STL and a case file made from icebreaker-reduced with it; the mesh path in the
    case file is relative, as a user writes it, so the tests run from that folder."""
    from icesph.cli import main

    where = tmp_path_factory.mktemp("own_hull")
    made = where / "from_icesph_hull.stl"
    assert main(["hull", *sum((["--set", f"{k}={v}"] for k, v in KEYS.items()), []), "--out", str(made)]) == 0
    m = trimesh.load(made, process=False)
    v = np.asarray(m.vertices) @ rotation_matrix([0.0, 0.0, 90.0]).T  # the bow along +y
    v = (v - [0.0, v[:, 1].min(), 0.0] + [0.25, 0.0, 0.0]) * 1000.0  # off the centreline, in mm
    trimesh.Trimesh(v, m.faces, process=False).export(where / "user_hull.stl")
    table = tomllib.loads(case_path("icebreaker-reduced").read_text())
    table["setup"]["ship"] = dict(SHIP)
    (where / "my_icebreaker.toml").write_text(tomli_w.dumps(table))
    return where


@pytest.fixture
def in_user_folder(user_case, monkeypatch):
    monkeypatch.chdir(user_case)
    return user_case


def _load(extra=()):
    return load_case("my_icebreaker.toml", icebreaker.QUICK + list(extra))


def _parametric(extra=()):
    return load_case("icebreaker-reduced", icebreaker.QUICK + [f"setup.ship.{k}={v}" for k, v in KEYS.items()]
                     + list(extra))


@pytest.mark.parametrize("as_given", [
    [],  # the user's file: in mm, the bow along +y, off the centreline
    ['setup.ship={type="mesh", file="from_icesph_hull.stl", draft=0.34}'],  # as icesph hull wrote it (m, float32:
])                                                                         # its waterline 4e-9 m off the draft)
def test_the_rotated_stl_is_measured_as_the_hull_it_was_made_from(in_user_folder, as_given):
    # Measured on the mesh at the draft: the beam is the changed beam (float32 STL: to 1 um), the waterline
    # length the parametric mesh's, the stem's angles the parametric mesh's (to 1e-3 deg: float32 normals), and
    # so Lindqvist's estimate (L, B, T and the angles) is the parametric hull's to 1e-5. Riska also takes the
    # bow and midbody lengths, measured where the waterline comes within 1e-5 of its full breadth: the keys to
    # 0.05 m (the shoulder's curve meets the full breadth tangentially), Riska to 1%.
    cfg, ref = _load(as_given), _parametric()
    ship = cfg.setup.ship
    p = HullParameters(**KEYS)
    name = "from_icesph_hull.stl" if as_given else "user_hull.stl"
    assert ship.file == str((in_user_folder / name).resolve())  # absolute, for the run's case.toml
    assert ship.beam == pytest.approx(1.1, abs=1e-6)
    mine, theirs = icebreaker.ship_for_ice(ship), ship_from_hull(p)
    assert mine.length == pytest.approx(hydrostatics(hull_mesh(p), p.draft).waterline_length, abs=1e-5)
    assert mine.draft == 0.34 and mine.beam == pytest.approx(1.1, abs=1e-6)
    for angle in ("stem_angle_deg", "entrance_angle_deg", "flare_angle_deg"):
        assert getattr(mine, angle) == pytest.approx(getattr(theirs, angle), abs=1e-3)
    assert abs(mine.stem_angle_deg - 30.0) < 1e-3 and abs(mine.entrance_angle_deg - 35.0) < 1e-3
    assert abs(ship.bow_length - 1.6) < 0.05 and abs(ship.parallel_midbody_length - 1.9) < 0.05
    est, est_ref = icebreaker.estimates(cfg), icebreaker.estimates(ref)
    assert est["lindqvist"] == pytest.approx(est_ref["lindqvist"], rel=1e-5)
    assert est["riska"] == pytest.approx(est_ref["riska"], rel=0.01)
    default = icebreaker.estimates(load_case("icebreaker-reduced", icebreaker.QUICK))
    assert est["lindqvist"] > 1.1 * default["lindqvist"]  # not the default hull's angles and beam
    # placed as the case says: its surface is the parametric hull's, placed by its keys, to float32 rounding
    from scipy.spatial import cKDTree

    a, b = icebreaker.hull_surface(cfg).vertices, icebreaker.hull_surface(ref).vertices
    assert cKDTree(b).query(a)[0].max() < 1e-6 and cKDTree(a).query(b)[0].max() < 1e-6
    lo, hi = a.min(axis=0), a.max(axis=0)
    assert lo[2] == pytest.approx(cfg.water.level - 0.34, abs=1e-9)  # the keel at the draft
    assert hi[1] == pytest.approx(-lo[1], abs=1e-6)  # on the course
    # the resistance window opens when the stem has gone the measured bow length past the edge
    assert icebreaker.resistance_window(cfg)[0] == pytest.approx((cfg.setup.start_gap + ship.bow_length)
                                                                 / cfg.setup.speed, rel=1e-12)


def test_the_mesh_measures_the_parametric_hull_by_its_keys():
    # On the parametric hull's own mesh (float64): the stem at the waterline where its lines put it; the facet
    # there faces (tan alpha, 1, -tan alpha / tan phi), normalised, forward and down (the bow's surface holds
    # the stem's direction (-1/tan phi, 0, -1) and the waterline's (-1, tan alpha, 0): their cross product);
    # the bow and midbody lengths are its keys to 0.05 m (the shoulder's curve and the stern's reach the full
    # breadth tangentially, and the measure takes the breadth within 1e-5 of the largest). A hull mesh without
    # a draft is an error.
    import math

    from icesph.bodies.hull import bow_angles, waterline_lengths

    for p in (HullParameters(), HullParameters(**KEYS)):
        mesh = hull_mesh(p)
        stem_x, bow, midbody = waterline_lengths(mesh, p.draft)
        assert stem_x == pytest.approx(p.stem_x, abs=1e-12)
        assert abs(bow - p.bow_length) < 0.05 and abs(midbody - p.parallel_midbody_length) < 0.05
        ta, cp = math.tan(math.radians(p.entrance_angle_deg)), 1.0 / math.tan(math.radians(p.stem_angle_deg))
        n = np.array([ta, 1.0, -ta * cp])
        np.testing.assert_allclose(bow_angles(mesh, [0.0], draft=p.draft)[0].normal, n / np.linalg.norm(n),
                                   atol=1e-9)
        measured = ship_from_hull(mesh, p.draft)
        assert (measured.bow_length, measured.parallel_midbody_length) == (bow, midbody)
        assert measured.stem_angle_deg == pytest.approx(ship_from_hull(p).stem_angle_deg, abs=1e-9)
    with pytest.raises(ValueError, match="give the draft"):
        ship_from_hull(mesh)


@pytest.mark.parametrize("extra, match", [
    (["setup.ship.rotation_deg=[0.0, 0.0, 90.0]"],  # the bow to -x: the transom leads
     r"setup\.ship\.rotation_deg = \[0\.0, 0\.0, 90\.0\]: the waterline's foremost end, where the bow must be, "
     r"faces forward but vertically .*the bow points the wrong way; expected .*x towards the bow and z up"),
    (["setup.ship.rotation_deg=[180.0, 0.0, -90.0]"],  # upside down
     r"setup\.ship\.rotation_deg = \[180\.0, 0\.0, -90\.0\]: .*the bow points the wrong way"),
    (["setup.ship.rotation_deg=[0.0, 0.0, 0.0]"],  # left as the file came: the length along y
     r"setup\.ship\.rotation_deg = \[0\.0, 0\.0, 0\.0\]: the waterline is 1\.1 m along x and 5\.09\d* m along y, "
     r"so the hull's length lies across the course"),
    (["setup.ship.draft=0.5"],  # the hull is 0.495 m deep
     r"setup\.ship\.draft = 0\.5: the mesh is 0\.495 m high from its lowest point \(the keel\) to its top, so at "
     r"this draft it floats under water; expected a draft below its height"),
    (["setup.ship.file=\"open_hull.stl\""],
     r"setup\.ship\.file = '.*open_hull\.stl': the mesh is open \(\d+ edge\(s\) belong to one triangle only\); "
     r"expected a closed, watertight surface"),
    (["setup.ship.file=\"absent.stl\""], r"setup\.ship\.file = '.*absent\.stl': no such file"),
    (["setup.ship.type=\"stl\""], r"setup\.ship\.type = 'stl': expected one of 'hull', 'mesh'"),
    (["setup.ship.translate=[0, 0, 0]"], r"setup\.ship\.translate = \[0, 0, 0\]: unknown key"),
])
def test_a_mesh_the_case_cannot_use_is_one_line_naming_the_key(in_user_folder, extra, match):
    m = trimesh.load(in_user_folder / "user_hull.stl", process=False)
    trimesh.Trimesh(m.vertices, m.faces[10:], process=False).export(in_user_folder / "open_hull.stl")
    with pytest.raises(CaseError) as e:
        _load(extra)  # refused as the case file is read: before any particle is made
    text = str(e.value)
    assert "\n" not in text and text.startswith(f"{extra[0]}: "), text
    import re

    assert re.search(match, text), text


def test_a_mesh_wider_than_the_sheet_is_refused_before_any_work(in_user_folder):
    from icesph.run import Simulation

    with pytest.raises(CaseError, match=r"^setup\.sheet_width = 1\.15: expected wider than the hull's beam \(1\.1 m, "
                                        r"measured on setup\.ship\.file\) and four spacings"):
        Simulation(_load(["setup.sheet_width=1.15"]))


@pytest.mark.slow
def test_the_user_stl_runs_in_the_reduced_case_quick(in_user_folder):
    # The quick variant of icebreaker-reduced with the user's hull: the bow breaks ice and the ice resists it,
    # the check passes what a quick run shows and says what it leaves to a run with a window, the hull's
    # particles are those of the parametric hull it was made from (the placement, to the particle), the run's
    # case.toml reads back (the study re-reads it), and the pictures are drawn, the bow in perspective.
    import h5py

    from icesph.cases.icebreaker.bow3d import VIEWS, bow_figure, bow_region
    from icesph.materials import material_from_config
    from icesph.run import run_case

    cfg = _load()
    out = in_user_folder / "run"
    res = run_case(cfg, out, progress=False, plots=True, log=lambda *a: None)
    b = icebreaker.breaking(out, cfg)
    assert b["cracked_at_bow"] >= 1
    assert np.mean(-res.series["ship_fx"][res.series["time"] > 0.15]) > 0.0
    checks = icebreaker.check(out, res.series, cfg)
    assert [c.verdict for c in checks] == ["PASS", "PASS"] and all(np.isfinite(c.measured) for c in checks)
    lines = icebreaker.details(out, res.series, cfg)
    assert lines[0].startswith("no resistance window on this sheet: it is 0.8 m long") and "nan" not in " ".join(lines)
    assert f"phi = {icebreaker.ship_for_ice(cfg.setup.ship).stem_angle_deg:.2f} deg" in " ".join(lines)
    again = load_case(out / "case.toml")
    assert again.setup.ship.model_dump() == cfg.setup.ship.model_dump()
    assert icebreaker.estimates(again) == icebreaker.estimates(cfg)
    # the hull's particles at t = 0: the parametric hull's, kept as the case keeps them
    snaps = sorted((out / "snapshots").glob("snap_*.h5"))
    with h5py.File(snaps[0], "r") as f:
        x, body = f["position"][...], f["body"][...]
    ship = x[body == body.max()]
    s = cfg.setup
    ref = shape_particles(icebreaker.hull_surface(_parametric()), cfg.numerics.spacing, 3, 3)
    ref = ref[(ref[:, 2] < cfg.water.level + s.hull_top_margin) & (ref[:, 0] > -s.start_gap - s.hull_keep_length)]
    key = lambda p: set(map(tuple, np.round(p / (0.5 * cfg.numerics.spacing)).astype(int)))  # noqa: E731
    assert len(ship) == len(ref) > 1000 and key(ship) == key(ref)
    for name in ("ice_resistance.png", "breaking_bow.png", "breaking_stern.png", "breaking_pattern_0.png"):
        assert (out / name).is_file(), name
    # the bow's picture: two perspective views, from below and from above the water; every ice particle drawn
    # is in the bow's region, the crack at the stem among them (at the softened strain: black)
    fig, drew = bow_figure(snaps[-1], cfg)
    axes = [ax for ax in fig.axes if ax.name == "3d"]
    from icesph.io.plots import plt

    plt.close(fig)
    assert [(ax.elev, ax.azim) for ax in axes] == [(e, a) for _, e, a in VIEWS] and VIEWS[0][1] < 0 < VIEWS[1][1]
    assert all(ax._focal_length < 1.0 for ax in axes)  # perspective (orthographic is infinite)
    with h5py.File(snaps[-1], "r") as f:
        x = f["position"][...]
    lo, hi = bow_region(cfg, drew["time"])
    assert len(drew["ice"]) > 100 and drew["triangles"] > 1000
    assert np.all((x[drew["ice"]] >= lo) & (x[drew["ice"]] <= hi))
    # the faces go to matplotlib as one (n, 4, 3) array, not a ragged list, whose padding matplotlib fills with
    # uninitialised memory and then autoscales on (a CI run read inf there)
    for ax in axes:
        (faces,) = [c._faces for c in ax.collections]
        assert faces.shape == (drew["triangles"] + len(drew["ice"]), 4, 3) and np.all(np.isfinite(faces))
    assert drew["strain"].max() >= material_from_config(cfg.material).softened_strain
