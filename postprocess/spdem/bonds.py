"""Bond statistics from the per-atom bond counters of the hooke/bond model.

The model keeps, per sub-particle, the number of intact bonds (``f_intactBonds``) and of
bonds broken so far (``f_brokenBonds``; also ``f_brokenBondsTension`` and
``f_brokenBondsShear``). A bond joins two sub-particles and is counted on both, so the
number of bonds in the system is half the sum of the per-atom counts.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike

from .dump import Frame

__all__ = [
    "BROKEN_BONDS_COLUMN",
    "INTACT_BONDS_COLUMN",
    "broken_bonds_vs_strain",
    "mean_coordination",
    "total_bonds",
]

BROKEN_BONDS_COLUMN = "f_brokenBonds"
INTACT_BONDS_COLUMN = "f_intactBonds"


def mean_coordination(intact_bonds_per_atom: ArrayLike) -> float:
    """Mean number of intact bonds per sub-particle (the paper's coordination number, 5.26)."""
    values = np.asarray(intact_bonds_per_atom, dtype=np.float64)
    if values.size == 0:
        raise ValueError("no atoms")
    return float(values.mean())


def total_bonds(per_atom_counts: ArrayLike, counted_on_both_atoms: bool = True) -> float:
    """Number of bonds from per-atom counts: ``sum / 2`` (each bond is on two atoms)."""
    total = float(np.asarray(per_atom_counts, dtype=np.float64).sum())
    return total / 2.0 if counted_on_both_atoms else total


def broken_bonds_vs_strain(
    frames: Sequence[Frame],
    steps: ArrayLike,
    strain: ArrayLike,
    column: str = BROKEN_BONDS_COLUMN,
) -> tuple[np.ndarray, np.ndarray]:
    """(strain, total broken bonds) at each dump frame.

    The strain at a frame is interpolated in the thermo series (``steps``, ``strain``) at
    the frame's timestep; the broken-bond total is :func:`total_bonds` of ``column``.
    """
    st = np.asarray(steps, dtype=np.float64)
    ee = np.asarray(strain, dtype=np.float64)
    timesteps = np.array([f.timestep for f in frames], dtype=np.float64)
    broken = np.array([total_bonds(f.column(column)) for f in frames], dtype=np.float64)
    return np.interp(timesteps, st, ee), broken
