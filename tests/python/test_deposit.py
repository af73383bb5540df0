"""The deposit of agglomerate copies (spdem.scenes.packing, bed_generation placement=deposit):
in a crowded cylinder every copy is inside the wall and above the floor and no two copies'
sub-spheres come closer than 2 r_i + the clearance; the same seed places the same copies."""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

from spdem.scenes.packing import _deposit_bed
from spdem.scenes.spheres import read_spheres
from spdem.scenes.template_library import library_template

R_CYL, N_AGG, CLEARANCE_FACTOR = 0.014, 24, 0.02


def _deposit(seed: int) -> tuple[np.ndarray, float]:
    sf = read_spheres(library_template("reduced", "sphere", 5.5e-3, 5.0, "smooth"))
    copies = np.stack(_deposit_bed(sf.xyz, sf.r, N_AGG, R_CYL, 5.5e-3 * 1.003, seed, 32, CLEARANCE_FACTOR))
    return copies, float(sf.r.max())


def test_copies_clear_each_other_the_wall_and_the_floor() -> None:
    copies, r = _deposit(3)
    lim = 2 * r + CLEARANCE_FACTOR * r
    pts = copies.reshape(-1, 3)
    owner = np.repeat(np.arange(len(copies)), copies.shape[1])
    pairs = cKDTree(pts).query_pairs(lim * (1 - 1e-9), output_type="ndarray")
    across = pairs[owner[pairs[:, 0]] != owner[pairs[:, 1]]]
    assert len(across) == 0, f"{len(across)} sub-sphere pairs of different copies closer than {lim:g} m"
    assert (np.hypot(pts[:, 0], pts[:, 1]) + r <= R_CYL).all() and (pts[:, 2] - r >= 0).all()
    # crowded: the copies touch (some pair of copies within 1.5 lim), so the test has teeth
    near = cKDTree(pts).query_pairs(1.5 * lim, output_type="ndarray")
    assert (owner[near[:, 0]] != owner[near[:, 1]]).any()


def test_the_same_seed_places_the_same_copies() -> None:
    a, _ = _deposit(5)
    b, _ = _deposit(5)
    assert np.array_equal(a, b)
