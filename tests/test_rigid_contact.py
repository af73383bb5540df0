"""Contacts between rigid bodies (fix rigid molecule, bed_generation's settle=rigid): their
damping uses the bodies' masses on any number of MPI ranks.

Two bodies of sub-particles in a row, A (2 sub-particles) and B (3), meet head-on at +-v; their
front sub-particles touch where 2 ranks cut the box, so there the contact's other atom is a
ghost. hooke/bond takes m_eff from LIGGGHTS' per-atom body masses (PairGran::mass_rigid); its
communication to the ghosts cast the mass to an integer (0 for any body under 1 kg), so on 2
ranks each rank damped the contact with its own body against one sub-particle: a restitution
other than one rank's, and unequal forces on the two bodies (momentum not conserved).
patches/0005-pair-gran-rigid-mass-ghosts.patch keeps the double. On paper: the bodies move as
two masses M_A, M_B on the contact's spring-dashpot, zeta = gamman m_eff / (2 sqrt(K_N m_eff)),
m_eff = M_A M_B / (M_A + M_B), rebounding at e* (the force cut at zero,
tests/test_pair_restitution.py); the momentum M_A v_A + M_B v_B stays what it was.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from tests.lmp import read_table, run_deck
from tests.test_bond_pair import KN, MASS
from tests.test_pair_restitution import restitution_without_pull

NA, NB, V = 2, 3, 0.05
M_EFF = NA * NB * MASS / (NA + NB)
ZETA = 0.2  # the damping ratio of the bodies' contact on paper


@pytest.mark.parametrize("nprocs", [1, 2])
def test_rigid_bodies_rebound_with_their_masses_damping(liggghts: Path, tmp_path: Path, nprocs: int) -> None:
    gn = 2 * ZETA * math.sqrt(KN / M_EFF)  # gamman with zeta = ZETA at m_eff
    out = run_deck("rigid_rebound.in", tmp_path, {"gn": gn, "v": V, "nA": NA, "nB": NB}, nprocs=nprocs)
    if nprocs == 2:
        assert "2 by 1 by 1 MPI processor grid" in out
    t = read_table(tmp_path / "rigid_rebound.txt")
    assert t["vA"][0] == pytest.approx(V) and t["vB"][0] == pytest.approx(-V)
    assert t["vA"][-1] < 0 < t["vB"][-1], "the bodies rebounded"
    p0 = (NA - NB) * MASS * V
    drift = np.abs(t["p"] - p0).max() / (NB * MASS * V)
    assert drift < 1e-6, f"momentum not conserved: {drift:.3g} of body B's"
    e = (t["vB"][-1] - t["vA"][-1]) / (2 * V)
    assert e == pytest.approx(restitution_without_pull(ZETA), rel=0.01), (e, restitution_without_pull(ZETA))
