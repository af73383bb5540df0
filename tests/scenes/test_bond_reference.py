"""bond_reference: a bond's rest length. ``formation`` (the scenes' default): stress-free where it
formed; ``contact``: r_i + r_j, so a bond formed across a gap starts in tension K_N (d - r_i - r_j)
and every bond whose tension exceeds R_NB breaks at once. Counted on paper from the template."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from scipy.spatial import cKDTree

from spdem.readers.run_outputs import read_table
from spdem.running.runner import run_dir
from spdem.scenes.material import material
from spdem.scenes.render import render
from spdem.scenes.spheres import read_spheres
from spdem.scenes.template_library import library_template

VALUES = {"strain_max": 0.002, "output_strain": 0.0005, "dump_strains": ""}


def _overstretched() -> tuple[Path, int, int]:
    """The reduced smooth cylinder, its bonds, and those K_N (d - 2 r_i) > R_NB would break."""
    mat = material("reduced")
    path = library_template("reduced", "cylinder", 5.5e-3, 5.0, "smooth")
    sf = read_spheres(path)
    pairs = cKDTree(sf.xyz).query_pairs((1 + sf.header["bond_gap"]) * 2 * mat.r_sub, output_type="ndarray")
    d = np.linalg.norm(sf.xyz[pairs[:, 1]] - sf.xyz[pairs[:, 0]], axis=1)
    return path, len(d), int(np.count_nonzero(mat.kn * (d - 2 * mat.r_sub) > mat.rnb))


def test_the_deck_says_which_rest_length(tmp_path: Path) -> None:
    for ref, word in (("formation", "bondReferenceFormation on"), ("contact", "bondReferenceFormation off")):
        render("tensile", {**VALUES, "bond_reference": ref}, tmp_path / ref)
        assert word in (tmp_path / ref / "in.tensile").read_text()


def test_bonds_at_contact_length_beyond_their_strength_break_at_once(liggghts: Path, tmp_path: Path) -> None:
    template, bonds, over = _overstretched()
    assert 0 < over < bonds  # the smooth recipe's gap (0.105 at 5 per radius) reaches beyond R_NB / K_N
    first = {}
    for ref in ("formation", "contact"):
        d = tmp_path / ref
        render("tensile", {**VALUES, "bond_reference": ref, "template": str(template)}, d)
        assert run_dir(d, timeout=600, force=True).ok
        first[ref] = int(read_table(d / "tensile.txt")["broken"][0])
    assert first["formation"] == 0
    # each over-tensioned bond breaks on its first step and no other (measured: 370 of 1725)
    assert first["contact"] == over, (first, over)


@pytest.mark.parametrize("bad", ["contacts", "on"])
def test_an_unknown_rest_length_is_refused(tmp_path: Path, bad: str) -> None:
    from spdem.scenes.errors import SceneError

    with pytest.raises(SceneError, match="bond_reference"):
        render("tensile", {**VALUES, "bond_reference": bad}, tmp_path / "x")
