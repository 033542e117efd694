"""The grid kernel's shortcuts change nothing: leaping across open floor by the clearance finds
the same walls as stepping cell by cell, and the clearance is the true chessboard distance."""

from __future__ import annotations

import numpy as np

from evosub.worlds.grid import disc_overlaps_solid
from evosub.worlds.kinematic.grid import cast, clearance, disc_hits


def _grid(seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    solid = np.zeros((60, 90), dtype=bool)
    for _ in range(25):  # scattered blocks and thin walls, with wide open floor between
        y, x = rng.integers(0, 60), rng.integers(0, 90)
        solid[y : y + rng.integers(1, 8), x : x + rng.integers(1, 8)] = True
    return solid


def test_clearance_is_the_chessboard_distance_to_the_nearest_solid_cell():
    solid = _grid(0)
    ny, nx = solid.shape
    padded = np.pad(solid, 1, constant_values=True)  # outside the grid counts as solid
    ys, xs = np.nonzero(padded)
    brute = np.zeros(solid.shape, dtype=int)
    for iy in range(ny):
        for ix in range(nx):
            brute[iy, ix] = np.max(np.abs([ys - (iy + 1), xs - (ix + 1)]), axis=0).min()
    np.testing.assert_array_equal(clearance(solid), brute)


def test_leaping_rays_and_discs_agree_with_the_plain_traversal():
    rng = np.random.default_rng(1)
    for seed in range(3):
        solid = _grid(seed)
        leap, plain = clearance(solid), np.zeros(solid.shape, np.int32)  # 0: never leap
        res, ox, oy = 0.125, -2.0, 1.0
        free = np.argwhere(~solid)
        leaps = 0
        for iy, ix in free[rng.choice(len(free), 300)]:
            x = ox + (ix + rng.random()) * res
            y = oy + (iy + rng.random()) * res
            a = rng.uniform(-np.pi, np.pi)
            c, s = np.cos(a), np.sin(a)
            got = cast(solid, leap, res, ox, oy, x, y, c, s, 24.0)
            want = cast(solid, plain, res, ox, oy, x, y, c, s, 24.0)
            assert abs(got - want) < 1e-9, (x, y, a, got, want)
            leaps += leap[iy, ix] >= 3
            r = rng.uniform(0.05, 0.6)
            assert disc_hits(solid, leap, res, ox, oy, x, y, r) == disc_hits(
                solid, plain, res, ox, oy, x, y, r)
        assert leaps > 50  # the shortcut was taken, not only the plain path


def test_the_spec_layers_numpy_disc_check_is_the_kernels():
    """``evosub validate`` checks fleet start poses in numpy (no numba at start-up): the same
    answer as the compiled kernel's, discs inside, across and outside the grid."""
    rng = np.random.default_rng(4)
    for seed in range(3):
        solid = _grid(seed)
        clear = clearance(solid)
        res, ox, oy = 0.125, -1.0, 0.5
        h, w = solid.shape
        for _ in range(300):
            x = ox + rng.uniform(-0.5, w * res + 0.5)
            y = oy + rng.uniform(-0.5, h * res + 0.5)
            r = rng.uniform(0.05, 0.6)
            assert disc_overlaps_solid(solid, res, (ox, oy), (x, y), r) == bool(
                disc_hits(solid, clear, res, ox, oy, x, y, r)), (seed, x, y, r)
