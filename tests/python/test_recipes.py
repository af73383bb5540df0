"""The structure recipes (spdem.scenes.recipes) at 5 sub-particles per radius: the paper's counts
(nominal packing 0.5), no overlap, inside the agglomerate, the paper's coordination, the same
centres for a seed; the radial profiles add up to the whole; the centripetal packing packs."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial import cKDTree

from spdem.scenes.envelope import PAPER_COORDINATION
from spdem.scenes.material import material, sub_particles_for
from spdem.scenes.recipes import PYTHON_RECIPES, build, radial_profile
from spdem.scenes.spheres import contact_coordination

R_SUB = material("reduced", 5.0).r_sub
SHAPES = {"sphere": (7.5e-3, 0.0), "cylinder": (5.5e-3, 0.03)}


def _n(shape: str) -> int:
    radius, length = SHAPES[shape]
    vol = 4.0 / 3.0 * math.pi * radius**3 if shape == "sphere" else math.pi * radius**2 * length
    return sub_particles_for(vol, R_SUB, 0.5)


def _radial(shape: str, xyz: np.ndarray) -> np.ndarray:
    """Distance from the construction's centre (sphere) or axis (cylinder)."""
    return np.linalg.norm(xyz if shape == "sphere" else xyz[:, 1:], axis=1)


@pytest.mark.parametrize("shape", sorted(SHAPES))
@pytest.mark.parametrize("recipe", PYTHON_RECIPES)
def test_recipe_counts_overlaps_coordination(recipe: str, shape: str) -> None:
    radius, length = SHAPES[shape]
    n = _n(shape)
    b = build(recipe, shape, radius, R_SUB, n, length, seed=3)
    assert b.xyz.shape == (n, 3)
    d = cKDTree(b.xyz).query(b.xyz, k=2)[0][:, 1]
    assert d.min() >= 2 * R_SUB * (1 - 1e-5), f"{recipe}: centres {d.min() / (2 * R_SUB):.6f} diameters apart"
    assert _radial(shape, b.xyz).max() <= radius - R_SUB + 1e-9 * radius, "a sub-particle sticks out of R"
    z = contact_coordination(b.xyz, np.full(n, R_SUB), b.bond_gap).mean()
    assert z == pytest.approx(b.coordination, abs=1e-12)
    assert abs(z - PAPER_COORDINATION[shape]) <= 0.1


@pytest.mark.parametrize("recipe", PYTHON_RECIPES)
def test_recipe_deterministic_for_a_seed(recipe: str) -> None:
    radius, _ = SHAPES["sphere"]
    a = build(recipe, "sphere", radius, R_SUB, _n("sphere"), seed=5)
    b = build(recipe, "sphere", radius, R_SUB, _n("sphere"), seed=5)
    c = build(recipe, "sphere", radius, R_SUB, _n("sphere"), seed=6)
    assert np.array_equal(a.xyz, b.xyz) and a.bond_gap == b.bond_gap
    assert not np.allclose(a.xyz, c.xyz)


def test_radial_profile_adds_up() -> None:
    """Shell volumes times packing = the sub-particles' volume; the count-weighted mean of the
    shells' coordination = the whole's."""
    radius, length = SHAPES["cylinder"]
    b = build("gas", "cylinder", radius, R_SUB, _n("cylinder"), length, seed=2)
    prof = radial_profile(b.xyz, R_SUB, "cylinder", b.bond_gap, radius, length, bins=5)
    edges = np.linspace(0, radius, 6)
    shells = math.pi * np.diff(edges**2) * length
    v_sub = 4.0 / 3.0 * math.pi * R_SUB**3
    counts = np.asarray(prof["packing"]) * shells / v_sub
    assert counts.sum() == pytest.approx(len(b.xyz), rel=1e-9)
    assert np.average(prof["coordination"], weights=counts) == pytest.approx(b.coordination, rel=1e-9)


def test_centripetal_packing_packs_the_core() -> None:
    """shell_packed: the interior pushed to the centre before relaxing is denser in the inner
    half of the radius than the smooth recipe's random interior (same shell, same count)."""
    radius, _ = SHAPES["sphere"]
    n = _n("sphere")
    inner = {}
    for recipe in ("smooth", "shell_packed"):
        b = build(recipe, "sphere", radius, R_SUB, n, seed=1)
        prof = radial_profile(b.xyz, R_SUB, "sphere", b.bond_gap, radius, bins=4)
        inner[recipe] = float(np.mean(prof["packing"][:2]))
    assert inner["shell_packed"] > inner["smooth"] + 0.05, inner


def test_the_templates_command_writes_a_recipes_templates(tmp_path: Path) -> None:
    """`python -m spdem.scenes templates --structure gas`: the three templates in --work, their
    header naming the recipe and the seed; the shipped library untouched."""
    import subprocess
    import sys

    from spdem.scenes.template_library import LIBRARY

    before = sorted(p.name for p in LIBRARY.glob("*.txt"))
    cmd = [sys.executable, "-m", "spdem.scenes", "templates", "--structure", "gas", "--scale", "reduced"]
    subprocess.run([*cmd, "--work", str(tmp_path), "--seed", "4"], check=True, capture_output=True)
    for key in ("cylinder_R5_5mm", "sphere_R7_5mm", "sphere_R5_5mm"):
        head = (tmp_path / f"{key}.txt").read_text().splitlines()[2]
        assert "structure gas: random gas" in head and "seed 4" in head
    assert sorted(p.name for p in LIBRARY.glob("*.txt")) == before


def test_a_recipes_templates_record_follows_its_folder(tmp_path: Path) -> None:
    """templates.json names its templates relative to its folder: a moved or cloned folder (a
    calibrated set's templates in a fresh clone) reads its own files, not the first place's."""
    import shutil

    from spdem.studies.structure import recipe_templates

    first = tmp_path / "first"
    made = recipe_templates(first, "gas", 1, "reduced", 5.0)
    assert all(Path(m["template"]).parent == first.resolve() for m in made.values())
    moved = tmp_path / "moved"
    shutil.move(first, moved)
    again = recipe_templates(moved, "gas", 1, "reduced", 5.0)
    assert {k: Path(m["template"]) for k, m in again.items()} == {k: moved.resolve() / f"{k}.txt" for k in made}
    assert all(Path(m["template"]).is_file() for m in again.values())
