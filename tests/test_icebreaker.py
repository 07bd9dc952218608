"""The icebreaker in level ice (paper Sec. 5.4): the quick variant breaks ice at the bow and its check passes
what it can show; bad inputs are refused in one line before any work; the resistance window and its block
average. The user's own hull as a mesh: tests/test_icebreaker_hull.py."""

import numpy as np
import pytest

from icesph.analysis import block_average
from icesph.cases.icebreaker import case as icebreaker
from icesph.config import load_case
from icesph.errors import CaseError
from icesph.run import Simulation, run_case


@pytest.mark.slow
def test_quick_icebreaker_breaks_ice_at_the_bow(tmp_path):
    # The stem meets the edge of a 0.8 m x 1.2 m sheet (H/2) at 3 kn full scale for 0.25 s: ice along the
    # bow's path softens fully (a crack), the hull is pushed back (R > 0 once in contact: the ship does work on
    # the ice), and the sheet's far edges stay clamped (the intact sheet keeps most of its particles).
    cfg = load_case("icebreaker", icebreaker.QUICK)
    res = run_case(cfg, tmp_path / "run", progress=False, plots=False, log=lambda *a: None)
    b = icebreaker.breaking(tmp_path / "run", cfg)
    assert b["cracked_at_bow"] >= 1
    late = res.series["time"] > 0.15
    assert np.mean(-res.series["ship_fx"][late]) > 0.0
    assert res.series["sheet_fraction"][-1] > 0.9
    # the hull's parts add up to the hull (the same impulses summed in another order); this hull ends 0.5 m
    # aft of the stem, inside the bow, so the bow carries all of it
    parts = {name: res.series[f"{name}_fx"] for name, _ in icebreaker.HULL_ZONES}
    np.testing.assert_allclose(sum(parts.values()), res.series["ship_fx"], rtol=1e-9,
                               atol=1e-12 * np.max(np.abs(res.series["ship_fx"])))
    assert np.all(parts["ship_side"] == 0.0) and np.all(parts["ship_bottom"] == 0.0)
    # the snapshots' impulses: the hull particles' mean forces from 0.125 to 0.25 s add up to the mean of the
    # rows over that span (each row the mean over its output interval; the last interval is shorter), and the
    # resistance along the hull integrates to it
    from icesph.cases.icebreaker.hull_load import hull_load

    load = hull_load(tmp_path / "run", cfg, span=(0.1, 0.3))
    assert (load["first"], load["last"]) == pytest.approx((0.125, 0.25), abs=1e-3)
    t = res.series["time"]
    span = (t > load["first"] + 1e-9) & (t <= load["last"] + 1e-9)
    r = np.average(-res.series["ship_fx"][span], weights=np.diff(t)[span[1:]])
    assert r > 0 and load["R"] == pytest.approx(r, rel=1e-9)
    edges, along = load["along"]
    assert np.sum(along) * (edges[1] - edges[0]) == pytest.approx(r, rel=1e-9)
    assert load["peak"] > 0 and load["peak_at"][0] < 0.5  # on the kept 0.5 m of the bow
    # its check (`icesph check icebreaker --quick`) passes what a quick run shows, with no nan and no window
    # running backwards, and says what it leaves to a run on a sheet that holds a window
    checks = icebreaker.check(tmp_path / "run", res.series, cfg)
    assert [(c.name, c.verdict) for c in checks] == [("fully softened ice at the bow [-]", "PASS"),
                                                     ("R from first contact to the end [N]", "PASS")]
    assert all(np.isfinite(c.measured) for c in checks)
    lines = icebreaker.details(tmp_path / "run", res.series, cfg)
    text = " ".join(lines)
    assert lines[0].startswith("no resistance window on this sheet: it is 0.8 m long, and a window needs")
    assert "3.5 m" in lines[0] and "leaves R's mean over the window" in lines[0] and "nan" not in text


@pytest.mark.parametrize("override,match", [
    (["setup.start_gap=0.001"], r"setup.start_gap = 0.001: the hull starts inside the ice"),
    (["setup.speed=0.0"], r"setup.speed = 0.0: input should be greater than 0"),
    (["setup.sheet_width=0.9"], r"setup.sheet_width = 0.9: expected wider than the hull's beam"),
    (["setup.ship.draft=0.03", "setup.ship.panel_size=0.01"], r"setup.ship.draft = 0.03: the hull does not reach below the ice"),
    (["setup.ship.bow_length=9.0"], r"setup.ship.bow_length = 9.0: expected less than"),
    (['water.model="particles"', "water.depth=0.5", "water.tank_x=[-6.0, 1.0]", "water.tank_y=[-0.8, 0.8]",
      "water.sound_speed=40.0"], r"setup.hull_keep_length = 0.5: expected 0 with water as particles"),
    (['water.model="particles"', "water.depth=0.5", "water.tank_x=[-6.0, 1.0]", "water.tank_y=[-0.8, 0.8]",
      "water.sound_speed=40.0", "setup.hull_keep_length=0", "water.damping_length=1.0", "water.damping_rate=5.0"],
     r"water.damping_length = 1.0: the damping zones \(x < -5 m and x > 0 m\) reach the hull and the ice sheet"),
])
def test_bad_icebreaker_inputs_are_refused_before_any_work(override, match):
    with pytest.raises(CaseError, match=match):
        Simulation(load_case("icebreaker", icebreaker.QUICK + override))


def test_window_starts_when_the_bow_is_in_and_block_errors_shrink_with_noise():
    # The window opens when the stem has gone the bow's waterline length past the edge: (gap + L_bow) / V.
    cfg = load_case("icebreaker")
    start, end = icebreaker.resistance_window(cfg)
    assert start == pytest.approx((0.05 + 1.6) / 0.345)
    assert end == pytest.approx(20.0)
    # block average of a constant plus white noise: the mean to the noise's standard error, and the error
    # estimate within 40% of sigma / sqrt(n) with 8 blocks (a chi distribution with 7 degrees of freedom); a
    # linear drift shows as an error far larger than the noise's
    rng = np.random.default_rng(1)
    t = np.linspace(0.0, 10.0, 8001)
    y = 50.0 + rng.normal(0.0, 5.0, len(t))
    r = block_average(t, y, 2.0, 10.0, blocks=8)
    n = r["samples"]
    assert r["mean"] == pytest.approx(50.0, abs=4 * 5.0 / np.sqrt(n))
    assert r["stderr"] == pytest.approx(5.0 / np.sqrt(n), rel=0.4)
    drift = block_average(t, 50.0 + 2.0 * t, 2.0, 10.0, blocks=8)
    assert drift["stderr"] > 10 * 5.0 / np.sqrt(n)  # a 16 N drift: block means spread 16/sqrt(12), 26 times


def test_a_sheet_holds_a_window_from_the_bow_length_and_two_beams_on(tmp_path):
    # The window needs the bow's waterline length in the ice with the stem two beams short of the far clamp:
    # 1.6 + 2 x 0.95 = 3.5 m. A sheet that long has none (the check then asks only what the bow's entry can
    # show: a run without contact fails it); a longer one has, and a run that ends before the window opens
    # fails its check ("run too short"), never passes it.
    short = load_case("icebreaker-reduced", ["setup.sheet_length=3.5"])
    assert icebreaker.window_length(short) == pytest.approx(3.5, rel=1e-12) and not icebreaker.has_window(short)
    long = load_case("icebreaker-reduced", ["setup.sheet_length=3.52", "time.end_time=1.0"])
    assert icebreaker.has_window(long)
    t = np.arange(0.0, 1.0, 0.01)
    untouched = {"time": t, "ship_fx": np.zeros_like(t)}
    rows = {c.name: c for c in icebreaker.check(tmp_path, untouched, short)}
    assert rows["R from first contact to the end [N]"].verdict == "FAIL"
    rows = {c.name: c for c in icebreaker.check(tmp_path, {"time": t, "ship_fx": -np.ones_like(t)}, long)}
    assert rows["mean resistance R [N]"].verdict == "FAIL"
    assert rows["mean resistance R [N]"].tolerance.startswith("window opens at 4.87 s: run too short")


def test_collect_sweeps_tabulates_resistance_against_speed_for_each_thickness(tmp_path):
    # Synthetic runs (a resistance of 40 N + 100 N s/m times V, with noise, over 20 s) at two speeds for each
    # of the paper's thicknesses: the table gives back each mean within its noise and Lindqvist's estimate
    # for that hull, ice and speed, and the bow's share where the run recorded the hull's parts; the plot is
    # drawn.
    rng = np.random.default_rng(5)
    points = []
    for name in ("icebreaker", "icebreaker-60mm"):
        for speed in (0.115, 0.345):
            cfg = load_case(name, [f"setup.speed={speed}"])
            t = np.arange(0.0, 20.0, 0.01)
            series = {"time": t, "ship_fx": -(40.0 + 100.0 * speed + rng.normal(0.0, 5.0, len(t)))}
            if speed > 0.3:  # a run that recorded the hull's parts: 60%, 30% and 10% of R (the 60 mm run from
                for (zone, _), share in zip(icebreaker.HULL_ZONES, (0.6, 0.3, 0.1)):  # 15 s on: resumed)
                    series[f"{zone}_fx"] = np.where((t < 15.0) & ("60mm" in name), np.nan, share * series["ship_fx"])
            points.append((cfg, series, tmp_path / f"{name}-{speed}"))
    written = icebreaker.collect_sweeps(points, tmp_path)
    text = (tmp_path / "resistance.md").read_text()
    assert (tmp_path / "resistance.png").is_file() and (tmp_path / "penetration.md").is_file() and len(written) == 4
    rows = [line.split("|")[1:-1] for line in text.splitlines() if line.startswith("| 0.0")]
    assert len(rows) == 4
    for cfg, _, _ in points:
        row = next(r for r in rows if float(r[0]) == cfg.setup.thickness and float(r[1]) == pytest.approx(cfg.setup.speed))
        assert float(row[3]) == pytest.approx(40.0 + 100.0 * cfg.setup.speed, abs=0.5)
        assert float(row[5]) == pytest.approx(icebreaker.estimates(cfg)["lindqvist"], rel=1e-3)
        bow = {0.04: "0.60", 0.06: "0.60 (from 15 s)"}[cfg.setup.thickness] if cfg.setup.speed > 0.3 else "-"
        assert row[10].strip() == bow
    # the thickness's effect at each speed: both thicknesses ran at 0.115 and 0.345 m/s, with the same R law
    import re

    ratios = [re.match(r"- V = ([\d.]+) m/s: R at H = 0.06 m over R at 0.04 m: ([\d.]+) \(Lindqvist ([\d.]+)", line)
              for line in text.splitlines() if line.startswith("- V = ")]
    assert len(ratios) == 2 and all(ratios)
    for m in ratios:
        cfgs = {cfg.setup.thickness: cfg for cfg, _, _ in points if cfg.setup.speed == float(m[1])}
        assert float(m[2]) == pytest.approx(1.0, abs=0.02)
        assert float(m[3]) == pytest.approx(icebreaker.estimates(cfgs[0.06])["lindqvist"]
                                            / icebreaker.estimates(cfgs[0.04])["lindqvist"], abs=0.005)  # 3 digits


@pytest.mark.parametrize("reduced, full", [("icebreaker-reduced", "icebreaker"),
                                           ("icebreaker-reduced-60mm", "icebreaker-60mm")])
def test_reduced_cases_carry_the_paper_ice_and_hull_of_their_full_case(reduced, full):
    # A reduced case gives up resolution, sheet size and run time (its header says so), never the ice, the
    # water or the hull: its resistance is compared with the same Lindqvist and Riska figures as the full
    # case's. The paper's sets: H = 40 mm, rho 879, c = 12.5 kPa; H = 60 mm, rho 864, c = 17 kPa; E = 25 MPa.
    r, f = load_case(reduced), load_case(full)
    same = lambda a, b: a.model_dump() == b.model_dump()  # noqa: E731 (pydantic's == also compares which keys were set)
    assert same(r.material, f.material) and same(r.water, f.water) and same(r.physics, f.physics)
    assert same(r.setup.ship, f.setup.ship) and r.setup.thickness == f.setup.thickness
    assert r.setup.friction_coefficient == f.setup.friction_coefficient and r.setup.scale == f.setup.scale
    paper = {0.04: (879.0, 12.5e3), 0.06: (864.0, 17.0e3)}[r.setup.thickness]
    assert (r.material.density, r.material.cohesion, r.material.youngs_modulus) == (*paper, 25.0e6)
    assert r.numerics.spacing == pytest.approx(r.setup.thickness / 2)  # H/2: the coarsest that still bends
    assert icebreaker.estimates(r) == icebreaker.estimates(f)


def test_resistance_drift_is_the_change_across_the_window_over_the_mean():
    # R = 100 + 10 (t - start) N over a 4 s window with noise: it changes by 40 N across the window, whose mean
    # is 120 N, so the drift is 1/3 (the check calls a run settled below 0.1); a steady R with the same noise
    # drifts by less than 1% (the fit's slope error: sigma sqrt(12 / (n T^2)) T / R, about 1e-3 here).
    cfg = load_case("icebreaker-reduced-60mm", ["setup.speed=0.46", "time.end_time=5.87"])
    start, end = icebreaker.resistance_window(cfg)
    assert (start, end) == (pytest.approx((0.10 + 1.6) / 0.46), pytest.approx((0.10 + 4.5 - 2 * 0.95) / 0.46))
    rng = np.random.default_rng(3)
    t = np.arange(0.0, 5.87, 0.001)
    climbing = {"time": t, "ship_fx": -(100.0 + 10.0 * np.clip(t - start, 0.0, None) * 4.0 / (end - start)
                                        + rng.normal(0.0, 5.0, len(t)))}
    r = icebreaker.resistance(climbing, cfg)
    assert r["mean"] == pytest.approx(120.0, rel=0.01)
    assert r["drift"] == pytest.approx(40.0 / 120.0, rel=0.02)
    steady = {"time": t, "ship_fx": -(100.0 + rng.normal(0.0, 5.0, len(t)))}
    assert abs(icebreaker.resistance(steady, cfg)["drift"]) < 0.01


def test_resistance_by_position_compares_speeds_at_the_same_stem_position():
    # R against the stem's way into the ice x_s = V t - gap. A resistance set by the position alone (R = 80 N/m
    # times x_s, up to 2 m) gives the same R at both speeds in every bin (within the spread of the samples'
    # positions in a bin: 1% past the first bin); one set by the speed alone (R = 300 N s/m times V) gives the speeds' ratio
    # exactly. Binning by time instead of position, or leaving out the gap, fails the first.
    from icesph.cases.icebreaker.penetration import resistance_by_position, speed_effect

    def runs(law):
        out = []
        for speed in (0.345, 0.575):
            cfg = load_case("icebreaker-reduced-60mm", [f"setup.speed={speed}", "time.end_time=7.0"])
            t = np.arange(0.0, 2.7 / speed, 0.01)
            out.append((cfg, {"time": t, "ship_fx": -law(speed * t - cfg.setup.start_gap, speed)}))
        return out

    by_position = runs(lambda xs, v: 80.0 * np.clip(xs, 0.0, 2.0))
    edges, r = resistance_by_position(by_position[0][1], by_position[0][0], 0.2)
    mid = 0.5 * (edges[1:] + edges[:-1])
    np.testing.assert_allclose(r[mid < 1.9], 80.0 * mid[mid < 1.9], atol=80.0 * 0.345 * 0.01)  # a sample's way
    (effect,) = speed_effect(by_position, 0.2)
    assert effect["window"]["bins"] >= 3 and effect["entry"]["bins"] == 8
    assert abs(effect["window"]["low"] - 1.0) < 0.01 and abs(effect["window"]["high"] - 1.0) < 0.01
    assert abs(effect["entry"]["mean"] - 1.0) < 0.01
    (effect,) = speed_effect(runs(lambda xs, v: np.full_like(xs, 300.0 * v)), 0.2)
    assert effect["window"]["mean"] == pytest.approx(0.575 / 0.345, rel=1e-12)
    cfgs = [cfg for cfg, _ in by_position]
    assert effect["lindqvist"] == pytest.approx(icebreaker.estimates(cfgs[1])["lindqvist"]
                                                / icebreaker.estimates(cfgs[0])["lindqvist"], rel=1e-12)


def test_water_drag_study_pairs_runs_by_speed_and_compares_trends(tmp_path):
    # Runs with and without a drag at two speeds; a drag that scales R by (1 + 0.5 s/m V) at every position
    # (R = 80 N/m times x_s, up to 2 m, without it) gives with / without = 1 + 0.5 V at each speed, in the
    # window and over the bow's way in (the same samples), and, at the same stem position, a fast over slow
    # ratio of (1 + 0.5 * 0.575) / (1 + 0.5 * 0.345) with the drag and 1 without (within the spread of the
    # samples' positions in a bin, 1%). Pairing a drag run with the baseline of another speed, or taking the
    # ratio the other way round, fails the first.
    from icesph.cases.icebreaker.water_drag import drag_coefficient, drag_effect, write_water_drag

    points = []
    for speed in (0.345, 0.575):
        for drag in (0.0, 9.75):
            cfg = load_case("icebreaker-reduced-60mm", [f"setup.speed={speed}", "time.end_time=7.0",
                                                       f"water.drag_quadratic={drag}"])
            t = np.arange(0.0, 2.7 / speed, 0.01)
            scale = 1.0 + 0.5 * speed if drag > 0 else 1.0
            points.append((cfg, {"time": t, "ship_fx": -scale * 80.0 * np.clip(speed * t - cfg.setup.start_gap,
                                                                                0.0, 2.0)}))
    assert drag_coefficient(points[1][0]) == pytest.approx(2 * 0.06 * 9.75, rel=1e-12)
    (effect,) = drag_effect(points)
    rows = {(r["speed"], r["drag"]): r for r in effect["speeds"]}
    for speed in (0.345, 0.575):
        assert rows[(speed, 0.0)]["over_base"] == 1.0
        assert rows[(speed, 9.75)]["over_base"] == pytest.approx(1.0 + 0.5 * speed, rel=1e-12)
        assert rows[(speed, 9.75)]["entry_over_base"] == pytest.approx(1.0 + 0.5 * speed, rel=1e-12)
    trends = {t["drag"]: t for t in effect["trends"]}
    assert abs(trends[0.0]["window"]["mean"] - 1.0) < 0.01
    assert abs(trends[9.75]["window"]["mean"] - (1 + 0.5 * 0.575) / (1 + 0.5 * 0.345)) < 0.01
    assert trends[9.75]["cd"] == pytest.approx(1.17, rel=1e-12)
    # a drag run cut short is compared over its own, shorter window: the baseline's R there, not over its
    # longer window (where R is larger: it climbs with x_s)
    cut = load_case("icebreaker-reduced-60mm", ["setup.speed=0.345", "time.end_time=6.0", "water.drag_quadratic=9.75"])
    (short,) = drag_effect([points[0], (cut, points[1][1])])
    row = next(r for r in short["speeds"] if r["drag"] > 0)
    assert row["window"][1] == 6.0 and row["over_base"] == pytest.approx(1.0 + 0.5 * 0.345, rel=1e-12)
    with pytest.raises(ValueError, match="drag_quadratic"):
        write_water_drag([p for p in points if p[0].water.drag_quadratic > 0], tmp_path / "none", "cmd")
    assert not (tmp_path / "none").exists()
    md, png = write_water_drag(points, tmp_path, "cmd")
    assert "| 0.575 | 9.75 | 1.17 | 2.96-4.7 |" in md.read_text() and png.exists()


def test_sheet_width_study_pairs_widths_and_judges_the_two_percent_bar(tmp_path):
    # Runs of the 60 mm case at 4 kn on sheets 2.5, 3.5 and 4.5 m wide whose R is the narrow sheet's series
    # times 1.01 and 1.05 (sample by sample, so the ratios are exact and each run's block error scales with
    # it): the ratio's error is ratio * sqrt(2) * the narrow run's relative error. With 3 N of noise on 150 N,
    # 1.01 lies inside the 2% bar with two errors to spare (shown), 1.05 outside it with two errors to spare
    # (differs); with 15 N of noise the error is 0.0075, so 1.01 is inside the bar with one error but not with
    # two (not resolved); with 60 N the error of 1.05 is 0.034, so it is not outside the bar with two errors
    # (not resolved either). The sides stand (width - beam) / 2
    # from the hull. A run at another speed has no narrow partner and is left out. Taking the ratio the
    # other way round, or pairing across speeds, fails.
    from icesph.cases.icebreaker.sheet_width import clamp_distance, width_effect, write_sheet_width

    def runs(noise):
        rng = np.random.default_rng(7)
        base = None
        out = []
        for width, scale in ((2.5, 1.0), (3.5, 1.01), (4.5, 1.05)):
            cfg = load_case("icebreaker-reduced-60mm", ["setup.speed=0.46", "time.end_time=5.87",
                                                       f"setup.sheet_width={width}"])
            t = np.arange(0.0, 5.87, 0.01)
            if base is None:
                base = 150.0 + rng.normal(0.0, noise, len(t))
            out.append((cfg, {"time": t, "ship_fx": -scale * base}))
        other = load_case("icebreaker-reduced-60mm", ["setup.speed=0.345", "time.end_time=7.0",
                                                     "setup.sheet_width=3.5"])
        out.append((other, {"time": np.arange(0.0, 7.0, 0.01), "ship_fx": np.full(700, -100.0)}))
        return out

    points = runs(3.0)
    assert clamp_distance(points[0][0]) == pytest.approx(0.5 * (2.5 - 0.95), rel=1e-12)
    (effect,) = width_effect(points)
    assert (effect["thickness"], effect["speed"]) == (0.06, 0.46)
    rel = icebreaker.resistance(points[0][1], points[0][0])
    rel = rel["stderr"] / rel["mean"]
    mid, wide = effect["rows"]
    for row, scale in ((mid, 1.01), (wide, 1.05)):
        assert row["ratio"] == pytest.approx(scale, rel=1e-12)
        assert row["error"] == pytest.approx(scale * np.sqrt(2.0) * rel, rel=1e-9)
        assert row["ice"] == pytest.approx(2.5 / row["wide"], rel=1e-12)
    assert (mid["verdict"], wide["verdict"]) == ("shown", "differs")
    assert mid["clamp"] == pytest.approx((0.775, 1.275), rel=1e-12)
    (noisy,) = width_effect(runs(15.0))
    assert 0.005 < noisy["rows"][0]["error"] <= 0.01
    (noisier,) = width_effect(runs(60.0))
    assert noisier["rows"][1]["verdict"] == "not resolved" and noisier["rows"][1]["error"] > 0.015
    assert noisy["rows"][0]["verdict"] == "not resolved"
    md, png = write_sheet_width(points, tmp_path, "cmd")
    assert "| 60 | 0.46 | 2.5 -> 3.5 | 0.775 -> 1.27 |" in md.read_text() and png.exists()
    with pytest.raises(ValueError, match="sheet_width"):
        write_sheet_width(points[:1], tmp_path / "none", "cmd")


def test_study_refuses_what_is_not_a_sweep_folder_before_writing(tmp_path, capsys):
    # `study resistance runs/ib60/v*` also matches the runs' logs: one line naming the path, exit 2, nothing
    # written (not a traceback after the first folders were collected)
    from icesph.cases.icebreaker.study import main

    sweep = tmp_path / "v0.23"
    sweep.mkdir()
    (sweep / "sweep.json").write_text('{"points": [], "vary": []}')
    log = tmp_path / "v0.23.log"
    log.write_text("sweep point 0\n")
    results = tmp_path / "results"
    for folders, says in (([sweep, log], f"{log}: a file, not a sweep folder"),
                          ([tmp_path / "absent"], "no such folder"),
                          ([tmp_path], "no sweep.json there")):
        assert main(["resistance", *map(str, folders), "--results", str(results)]) == 2
        err = capsys.readouterr().err
        assert err.startswith("error: ") and says in err and err.count("\n") == 1, err
    assert not results.exists()


def test_breaking_measures_a_made_up_channel_and_pieces_exactly(tmp_path):
    # A last snapshot made by hand on the sheet's lattice (H/2: two layers), with the stem 2.5 m into a 3 m
    # sheet: a cracked strip |y| < 0.5 m from the entry edge to the stem; inside it three intact squares of
    # 10, 8 and 6 cells (pieces; their median side 0.16 m) and one cell (below the smallest piece, H^2 / dx^2
    # particles, so not counted). The 10-cell square is pushed 0.12 m down (submerged: more than H below the
    # sheet's bottom), the 8-cell one 0.03 m (less than that), the 6-cell one 0.25 m (also deeper than half
    # the draft); the one cell is thrown 0.2 m off the sheet's side; two hull particles must not count. Every
    # figure of the check follows from the construction: the channel's edge is the first intact row,
    # |y| = 0.5 + dx/2.
    import h5py

    from icesph.materials import material_from_config

    cfg = load_case("icebreaker", ["setup.sheet_length=3.0", "setup.sheet_width=1.2", "numerics.spacing=0.02"])
    s, dx, H = cfg.setup, cfg.numerics.spacing, cfg.setup.thickness
    nx, ny, nz = round(s.sheet_length / dx), round(s.sheet_width / dx), round(H / dx)
    i, j, k = (a.ravel() for a in np.meshgrid(np.arange(nx), np.arange(ny), np.arange(nz), indexing="ij"))
    bottom = cfg.water.level - H * cfg.material.density / cfg.water.density
    x0 = np.stack([(i + 0.5) * dx, -0.5 * s.sheet_width + (j + 0.5) * dx, bottom + (k + 0.5) * dx], axis=1)
    stem = 2.5
    time = (stem + s.start_gap) / s.speed
    softened = material_from_config(cfg.material).softened_strain
    strip = (np.abs(x0[:, 1]) < 0.5) & (x0[:, 0] < stem)
    eps = np.where(strip, 2.0 * softened, 0.0)
    disp = np.zeros_like(x0)

    def square(i0, j0, n):
        return (i >= i0) & (i < i0 + n) & (j >= j0) & (j < j0 + n)

    pieces = {10: square(20, 25, 10), 8: square(50, 26, 8), 6: square(80, 27, 6), 1: square(100, 30, 1)}
    for sel in pieces.values():
        eps[sel] = 0.0
    disp[pieces[10], 2] = -0.12
    disp[pieces[6], 2] = -0.25
    disp[pieces[8], 2] = -0.03  # below the sheet's bottom, but by less than H: not submerged
    disp[pieces[1], 1] = 0.5 * s.sheet_width + 0.2
    hull = np.array([[stem - 0.1, 0.0, -0.3], [stem - 0.5, 0.4, -0.2]])  # inside the channel, deep down
    position = np.concatenate([x0 + disp, hull])
    (tmp_path / "snapshots").mkdir()
    with h5py.File(tmp_path / "snapshots" / "snap_000001.h5", "w") as f:
        f["position"] = position
        f["displacement"] = np.concatenate([disp, np.zeros_like(hull)])
        f["plastic_strain"] = np.concatenate([eps, np.zeros(len(hull))])
        f["body"] = np.concatenate([np.full(len(x0), -1), np.zeros(len(hull), dtype=int)])
        f.attrs["time"] = time
    b = icebreaker.breaking(tmp_path, cfg)
    # l_c = (D / (rho_w g))^(1/4), D = E H^3 / (12 (1 - nu^2)), written out here (not the solver's function)
    m = cfg.material
    lc = (m.youngs_modulus * H**3 / (12.0 * (1.0 - m.poisson_ratio**2))
          / (cfg.water.density * abs(cfg.physics.gravity[2]))) ** 0.25
    assert b["stem_x"] == pytest.approx(stem, rel=1e-12)
    assert b["ice"] == len(x0)
    assert b["pieces"] == 3
    assert b["piece_size_over_lc"] == pytest.approx(8 * dx / lc, rel=1e-12)
    assert b["channel_over_beam"] == pytest.approx(2 * (0.5 + 0.5 * dx) / s.ship.beam, rel=1e-12)
    intact_in_strip = sum(int(np.sum(sel)) for sel in pieces.values())
    assert b["cracked_at_bow"] == int(np.sum(strip)) - intact_in_strip
    assert b["submerged"] == nz * (10 * 10 + 6 * 6)
    assert b["at_bilge"] == nz * 6 * 6
    assert b["thrown"] == nz



def test_the_hull_in_water_is_as_deep_as_the_water_s_kernel_reaches():
    # the ice needs three layers of hull; water as particles at twice the ice's spacing, h_w = 2 dx_w, reaches
    # 2 h_w = 8 ice spacings into it, and a thinner wall would leave the water beside it short of support
    from icesph.water.tank import water_reach

    water = ['water.model="particles"', "water.depth=0.5", "water.tank_x=[-6.0, 5.0]", "water.tank_y=[-1.5, 1.5]",
             "water.sound_speed=40.0"]
    assert water_reach(load_case("icebreaker-reduced")) == (0.0, None)
    assert water_reach(load_case("icebreaker-reduced", water)) == pytest.approx((0.16, 0.04))
    assert water_reach(load_case("icebreaker-reduced", water + ["water.spacing_ratio=1"])) == pytest.approx((0.08, 0.02))
