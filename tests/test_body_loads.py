"""Time-averaged ice loads on bodies (icesph.bodies.loads): the pressure map of a surface seen along an axis,
and the mean forces from the snapshots' impulses, which add up to the body's force in timeseries.csv."""

import numpy as np
import pytest

from icesph.bodies.loads import projected_pressure


@pytest.mark.parametrize("tilt_deg", [0.0, 60.0])
def test_projected_pressure_of_a_uniformly_loaded_tilted_plane_is_that_pressure(tilt_deg):
    # A plane through the x axis, tilted by theta about it (outward normal (0, sin, -cos): seen from below),
    # one particle per d x d of its area, each pushed by p0 d^2 along -n. Seen along z the particles are
    # d cos(theta) apart across x, so a cell of c x c holds c^2 / (d^2 cos) of them, whose push p0 d^2 times
    # |n_z| = cos sums to p0 c^2: every cell reads p0. Without the |n_a| factor a tilted plane reads p0 / cos
    # (twice it at 60 deg); without the projection on n, a friction force along the plane would count.
    p0, d, c = 3.0e4, 0.01, 0.04
    th = np.radians(tilt_deg)
    s = (np.arange(40) + 0.5) * d  # along the slope
    x = (np.arange(20) + 0.5) * d
    X, S = np.meshgrid(x, s, indexing="ij")
    pos = np.c_[X.ravel(), S.ravel() * np.cos(th), S.ravel() * np.sin(th)]
    n = np.tile([0.0, np.sin(th), -np.cos(th)], (len(pos), 1))
    along = np.tile([0.0, np.cos(th), np.sin(th)], (len(pos), 1))
    force = -p0 * d * d * n + 0.3 * p0 * d * d * along  # the push and a friction along the plane
    width = 40 * d * np.cos(th)
    e0, e1, p = projected_pressure(pos[:, :2], force, n, 2, c, (0.0, 0.0), (20 * d, width))
    assert p.shape == (5, round(width / c)) and np.all(np.isfinite(p))
    np.testing.assert_allclose(p, p0, rtol=1e-12)
    # two surfaces folded onto one view (the two sides of a hull): their mean
    both = projected_pressure(np.r_[pos[:, :2], pos[:, :2]], np.r_[force, 0.5 * force], np.r_[n, n], 2, c,
                              (0.0, 0.0), (20 * d, width), sides=2)[2]
    np.testing.assert_allclose(both, 0.75 * p0, rtol=1e-12)


def test_projected_pressure_leaves_empty_cells_nan():
    e0, e1, p = projected_pressure(np.array([[0.01, 0.01]]), np.array([[0.0, 0.0, 1.0]]),
                                   np.array([[0.0, 0.0, -1.0]]), 2, 0.02, (0.0, 0.0), (0.04, 0.04))
    assert p[0, 0] == pytest.approx(1.0 / 0.02**2) and np.isnan(p[1:, :]).all() and np.isnan(p[0, 1:]).all()
