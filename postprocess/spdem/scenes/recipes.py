"""Structure recipes: the ways of building an agglomerate template in Python, compared by the
structure study (spdem.studies.structure, docs/structure.md).

Every recipe places the paper's count of sub-particles (nominal packing fraction 0.5 of the
sphere or cylinder of radius R) and returns their centres and the bond gap g of the
bond-forming rule (neighbours closer than (1 + g)(r_i + r_j) are bonded, stress-free at
formation). Deterministic for a seed.

- ``smooth``: a shell of sub-particles on R - r_i, a random interior relaxed to no overlap,
  g chosen for the paper's coordination (spdem.scenes.envelope).
- ``gas``: no shell: a random gas in the whole of R - r_i relaxed to no overlap, the
  outermost centres held on R - r_i (an isotropic compression of a frictionless gas to
  packing 0.5 ends here: below jamming the relaxed state has no contacts); g for the
  paper's coordination. The surface is as rough as a random packing against a wall.
- ``shell_packed``: the smooth shell, and inside it the interior packed by a centripetal
  body force (towards the centre; the cylinder's axis) before the overlaps are relaxed:
  the packed recipe inside a fixed shell. g for the paper's coordination.
- ``packed`` is not made here: it is the agglomerate scene's body-force packing in LIGGGHTS
  with bonds at contact (spdem.studies.templates), shipped as templates/agglomerates/*_paper_*.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from spdem.scenes.envelope import PAPER_COORDINATION, _push_apart, gap_for_coordination, smooth_agglomerate
from spdem.scenes.errors import SceneError
from spdem.scenes.spheres import contact_coordination

PYTHON_RECIPES = ("smooth", "gas", "shell_packed")
GAS_STARTS = 8
RECIPES = PYTHON_RECIPES + ("packed",)


@dataclass(frozen=True)
class Built:
    xyz: (
        np.ndarray
    )  # centres (m) in the construction's frame: sphere about the origin, cylinder on the x axis, x in [0, L]
    bond_gap: float
    coordination: float
    note: str


@dataclass(frozen=True)
class Domain:
    """Where centres may lie: inside radius ``rho`` (sphere, or the cylinder about the x
    axis for x in [x0, x1])."""

    shape: str
    rho: float
    x0: float = 0.0
    x1: float = 0.0

    def radial(self, q: np.ndarray) -> np.ndarray:
        """Each point's radial vector from the centre (sphere) or the axis (cylinder)."""
        if self.shape == "sphere":
            return q.copy()
        v = q.copy()
        v[:, 0] = 0.0
        return v

    def clip(self, q: np.ndarray) -> np.ndarray:
        v = self.radial(q)
        rad = np.linalg.norm(v, axis=1)
        out = q - v * (1.0 - np.minimum(1.0, self.rho / np.maximum(rad, 1e-300)))[:, None]
        if self.shape == "cylinder":
            out[:, 0] = np.clip(out[:, 0], self.x0, self.x1)
        return out

    def sample(self, rng: np.random.Generator, n: int) -> np.ndarray:
        if self.shape == "sphere":
            u = rng.normal(size=(n, 3))
            u /= np.linalg.norm(u, axis=1)[:, None]
            return u * (self.rho * rng.uniform(size=n) ** (1.0 / 3.0))[:, None]
        ang = rng.uniform(0, 2 * math.pi, n)
        rad = self.rho * np.sqrt(rng.uniform(size=n))
        return np.stack([rng.uniform(self.x0, self.x1, n), rad * np.cos(ang), rad * np.sin(ang)], axis=1)


def relax(
    q: np.ndarray,
    d0: float,
    domain: Domain,
    fixed: np.ndarray | None = None,
    drift: float = 0.0,
    drift_sweeps: int = 0,
    sweeps: int = 6000,
    tol: float = 1e-6,
) -> np.ndarray:
    """Push the movable centres apart to distances >= d0 (1 - tol), kept in ``domain``; for the
    first ``drift_sweeps`` each movable centre also moves ``drift`` d0 towards the centre /
    axis every sweep (a centripetal body force against the push-apart: a packing)."""
    q = q.copy()
    fixed = np.zeros(len(q), bool) if fixed is None else fixed
    move = ~fixed
    for k in range(sweeps):
        disp, worst = _push_apart(q, d0, fixed if fixed.any() else None)
        if k >= drift_sweeps and worst <= tol:
            return q
        if k < drift_sweeps:
            v = domain.radial(q[move])
            rad = np.maximum(np.linalg.norm(v, axis=1), 1e-300)
            disp[move] -= drift * d0 * v / rad[:, None] * np.minimum(1.0, rad / d0)[:, None]
        q[move] = domain.clip(q[move] + disp[move])
    raise SceneError("structure", f"{move.sum()} sub-particles did not relax to no overlap in {sweeps} sweeps")


def _domain(shape: str, radius: float, r_sub: float, length: float, inset: float) -> Domain:
    if shape == "sphere":
        return Domain("sphere", radius - inset)
    return Domain("cylinder", radius - inset, r_sub, length - r_sub)


def gas(shape: str, radius: float, r_sub: float, n: int, length: float, seed: int) -> Built:
    dom = _domain(shape, radius, r_sub, length, r_sub)
    # a small agglomerate (5 per radius: 63 in the 5.5 mm sphere) can jam before it relaxes:
    # another start, derived from the seed (deterministic), up to ``GAS_STARTS`` in all
    for start in range(GAS_STARTS):
        rng = np.random.default_rng(seed if start == 0 else [seed, start])
        try:
            xyz = relax(dom.sample(rng, n), 2 * r_sub, dom)
        except SceneError:
            continue
        gap, z = gap_for_coordination(xyz, r_sub, PAPER_COORDINATION[shape])
        return Built(xyz, gap, z, f"random gas in R - r_i relaxed to no overlap, seed {seed} (start {start})")
    raise SceneError("structure", f"{n} sub-particles did not relax in {shape} R {radius:g} m from {GAS_STARTS} starts")


def shell_packed(
    shape: str, radius: float, r_sub: float, n: int, length: float, seed: int, drift: float = 0.02
) -> Built:
    base = smooth_agglomerate(shape, radius, r_sub, n, length, seed=seed)
    shell = base.xyz[: base.n_shell] - base.centre
    interior = base.xyz[base.n_shell :] - base.centre
    dom = _domain(shape, radius, r_sub, length, 2 * r_sub)
    q = np.vstack([shell, interior])
    fixed = np.r_[np.ones(len(shell), bool), np.zeros(len(interior), bool)]
    q = relax(q, 2 * r_sub, dom, fixed, drift=drift, drift_sweeps=1500)
    gap, z = gap_for_coordination(q, r_sub, PAPER_COORDINATION[shape])
    return Built(
        q, gap, z, f"smooth shell of {len(shell)}, interior packed centripetally ({drift:g} d per sweep), seed {seed}"
    )


def smooth(shape: str, radius: float, r_sub: float, n: int, length: float, seed: int) -> Built:
    a = smooth_agglomerate(shape, radius, r_sub, n, length, seed=seed)
    return Built(
        a.xyz - a.centre, a.bond_gap, a.coordination, f"smooth shell of {a.n_shell}, random interior, seed {seed}"
    )


BUILDERS: dict[str, Callable[..., Built]] = {"smooth": smooth, "gas": gas, "shell_packed": shell_packed}


def build(recipe: str, shape: str, radius: float, r_sub: float, n: int, length: float = 0.0, seed: int = 1) -> Built:
    """The centres and bond gap of ``recipe`` (one of PYTHON_RECIPES)."""
    if recipe not in BUILDERS:
        raise SceneError("recipe", f"must be one of {', '.join(PYTHON_RECIPES)} here, got {recipe!r}")
    return BUILDERS[recipe](shape, radius, r_sub, n, length, seed)


def radial_profile(
    xyz: np.ndarray, r_sub: float, shape: str, gap: float, radius: float, length: float = 0.0, bins: int = 8
) -> dict[str, list[float]]:
    """Packing fraction (sub-particle volume by centre, per radial shell of the nominal radius)
    and mean coordination per shell, from the centre (sphere) or the axis (cylinder) out."""
    c = xyz.mean(0)
    p = xyz - c
    rad = np.linalg.norm(p if shape == "sphere" else p[:, 1:], axis=1)
    edges = np.linspace(0.0, radius, bins + 1)
    k = np.clip(np.searchsorted(edges, rad, side="right") - 1, 0, bins - 1)
    z = contact_coordination(xyz, np.full(len(xyz), r_sub), gap)
    v_sub = 4.0 / 3.0 * math.pi * r_sub**3
    if shape == "sphere":
        vol = 4.0 / 3.0 * math.pi * np.diff(edges**3)
    else:
        vol = math.pi * np.diff(edges**2) * length
    counts = np.bincount(k, minlength=bins)
    zsum = np.bincount(k, weights=z, minlength=bins)
    return {
        "r_over_R": [float(x) for x in 0.5 * (edges[1:] + edges[:-1]) / radius],
        "packing": [float(x) for x in counts * v_sub / vol],
        "coordination": [float(x) for x in zsum / np.maximum(counts, 1)],
    }
