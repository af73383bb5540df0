"""Adhesion of new contacts (bondAdhesion on): sub-particles of one agglomerate that touch,
unbonded or after their bond broke, for adhesionAge bond again at rest length r_i + r_j
(never the compressed distance: no ratchet) with adhesionStrength times R_NB, R_TB."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from tests.lmp import read_table, run_deck

KN, RNB = 8.0e4, 1.6


def cycle(tmp_path: Path, extra: str) -> dict[str, np.ndarray]:
    run_deck("pair_adhesion.in", tmp_path, {"pair_extra": extra, "counted": int("bondAdhesion on" in extra)})
    return read_table(tmp_path / "adhesion.txt")


def test_loading_unloading_cycle_follows_the_adhesive_loop(liggghts: Path, tmp_path: Path) -> None:
    t = cycle(tmp_path, "bondFormUntil -1 bondAdhesion on adhesionAge 2e-5 adhesionStrength 0.5")
    gap, f = t["gap"], t["fx"]  # f > 0: the held atom is pulled towards atom 2 (tension)
    touching = gap < 0
    # compression, before and after the bond forms: the same line F = -K_N delta, no jump
    assert np.allclose(f[touching], KN * gap[touching], rtol=1e-6, atol=1e-9)
    assert t["adhered"].max() == 2, "one new bond (counted on both atoms)"
    # it forms once the pair has touched for adhesionAge, 2e-5 s = 200 steps of 1e-7 s (the
    # table every 2 steps: each end within 2 steps)
    first_touch = t["step"][touching][0]
    onset = t["step"][t["adhered"] == 2][0]
    assert (onset - first_touch) * 1e-7 == pytest.approx(2e-5, abs=4e-7)
    # tension after the contact: the new bond pulls, linearly, up to 0.5 R_NB, then breaks
    pulling = (gap > 0) & (f > 0)
    assert pulling.any()
    assert np.allclose(f[pulling], KN * gap[pulling], rtol=1e-6)
    assert f.max() == pytest.approx(0.5 * RNB, rel=0.02)
    assert t["broken"][-1] == 2 and np.all(f[t["step"] > t["step"][np.argmax(f)] + 100] == 0.0)
    # the loop: the work of pull-off, 1/2 (0.5 R_NB)^2 / K_N, is what the adhesion adds
    release = (t["step"] > t["step"][np.argmin(gap)]) & (gap > 0)
    work = np.trapezoid(np.maximum(f[release], 0.0), gap[release])
    assert work == pytest.approx(0.5 * (0.5 * RNB) ** 2 / KN, rel=0.05)


def test_without_adhesion_or_before_the_age_nothing_pulls(liggghts: Path, tmp_path: Path) -> None:
    off = cycle(tmp_path / "off", "bondFormUntil -1")
    assert np.all(off["fx"][off["gap"] > 0] <= 0.0) and off["intact"].max() == 0
    young = cycle(tmp_path / "young", "bondFormUntil -1 bondAdhesion on adhesionAge 1")  # never old enough
    assert np.all(young["fx"][young["gap"] > 0] <= 0.0) and young["adhered"].max() == 0
    # another agglomerate's sub-particle never adheres
    run_deck("pair_adhesion.in", tmp_path / "other", {"pair_extra": "bondFormUntil -1 bondAdhesion on", "agg2": 2})
    other = read_table(tmp_path / "other" / "adhesion.txt")
    assert other["adhered"].max() == 0


def _ball(workdir: Path) -> None:
    from spdem.scenes.compression import write_plate
    from tests.clusters import lattice_ball, write_atoms

    write_atoms(workdir, lattice_ball(3.0), offset=(0.0, 0.0, 3 * 1.1e-3 + 0.56e-3))
    write_plate(workdir / "plate.stl", 0.01)


def squeeze_cycles(workdir: Path, extra: str) -> tuple[list[float], list[float]]:
    """(largest overlap / r_i when squeezed, hull volume after the release) per cycle; the
    volume list starts with the ball before the first cycle."""
    from scipy.spatial import ConvexHull, cKDTree

    from spdem.readers.dump import read_dump

    _ball(workdir)
    run_deck("cluster_cycles.in", workdir, {"pair_extra": extra, "every": 1000})
    overlap, volume = [], []
    for k in range(0, 4):
        fr = read_dump(workdir / f"released_{k}.dump")[-1]
        volume.append(ConvexHull(np.stack([fr.column(c) for c in "xyz"], 1)).volume)
        if k:
            sq = read_dump(workdir / f"squeezed_{k}.dump")[-1]
            p = np.stack([sq.column(c) for c in "xyz"], 1)
            d, _ = cKDTree(p).query(p, k=2)
            overlap.append((1.1e-3 - d[:, 1].min()) / 0.55e-3)
    return overlap, volume


@pytest.mark.slow
def test_cyclic_squeezing_does_not_ratchet(liggghts: Path, tmp_path: Path) -> None:
    """Creep (tension and shear) and adhesion of new contacts on: three squeezes of a bonded
    ball by 14 % of its height. The largest overlap stays elastic (below 0.1 r_i) and the
    ball's volume after every release is within 2 % of its volume after the first one."""
    overlap, volume = squeeze_cycles(tmp_path / "laws", "bondCreepTime 1e-3 bondAdhesion on maxOverlap 0.3")
    assert max(overlap) < 0.1, overlap
    assert all(abs(v / volume[1] - 1.0) < 0.02 for v in volume[1:]), volume
    # the check can fail: the old healing (broken bonds re-form at the compressed distance, as
    # the rest length) ratchets the same squeezes to overlaps beyond the elastic bound
    healed, _ = squeeze_cycles(tmp_path / "healing", "bondFormUntil 1000000000 bondHealing on maxOverlap 0.9")
    assert min(healed) > 0.2, healed
