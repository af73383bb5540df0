"""Material parameters, temperature sets, the two scales and the time-step rule.

Everything here is plain arithmetic on the paper's Table 1 and Table 2 (SI units); the
jinja2 templates only print what this module computes, so the numbers have one source.

Temperature (Table 2): the four sets at 30, 35, 37 and 39 C are used exactly; any other
temperature takes the log-linear fit of the three softened points,
``ln f = -0.52 (T - 31.0 C)`` (capped at f = 1 below the softening start, 31 C), and is
refused outside [30, 39] C unless extrapolation is allowed explicitly.

Scales: ``paper`` uses Table 1 as it stands (r_i = 0.55 mm, ten sub-particle radii per
agglomerate radius of 5.5 mm). ``reduced`` uses coarser sub-particles, ``sub_per_radius``
of them per agglomerate radius (default 5, r_i = 1.1 mm), rescaled so that an
agglomerate keeps its stiffness and strength: with s = r_i / 0.55 mm,
K_N and K_T scale with s (a Young's modulus ~ K_N / r_i is kept), the bond strengths
R_NB and R_TB with s^2 (a stress ~ R / r_i^2 is kept), mu and the density are unchanged.

Damping: mass-scaled ``gamman`` (LIGGGHTS' name, 1/s) chosen from a normal restitution
coefficient e of a pair of equal sub-particles: for the linear spring-dashpot with
C_N = gamman m_eff, zeta = C_N / (2 sqrt(K_N m_eff)) and e = exp(-pi zeta / sqrt(1 -
zeta^2)), so zeta = -ln e / sqrt(pi^2 + ln^2 e) and gamman = 2 zeta sqrt(K_N / m_eff),
m_eff = m / 2. ``gammat`` = ``gamman``. The contact model scales the damping with
sqrt(f) (constant damping ratio) when the temperature factor f changes.

Time step: the contact model refuses dt above its stability limit
dt_crit = C exp(-D zeta) sqrt(m_min / k_max), k_max = f max(K_N, 2.5 K_T), zeta the normal
damping ratio of the lightest pair, with C and D read from the model's keyword table
(``HOOKE_BOND_CONSTANT(dt_crit_coeff, ...)``, ``(damping_stability, ...)`` in
plugin/hooke_bond_keywords.h, 0.3 and 2.6 when written; an error naming the file if it cannot be read): without damping the limit is 0.3 sqrt(m/k); with the contact
damping, bonded agglomerates were measured to break up at smaller steps. The renderer
applies the same limit before LIGGGHTS runs (see ``dt_limit``). Decks use dt = ``dt_factor`` sqrt(m_min / k_max) with
dt_factor = 0.1 by default (the paper's 1e-7 s is 0.036 sqrt(m/k)); a time step given by
hand above the limit is refused here with the limit in the message.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from pathlib import Path

from spdem.checkout import MODEL_TABLE
from spdem.model_keywords import KeywordTableError, model_keywords
from spdem.scenes.errors import SceneError
from spdem.targets import PAPER

# ---------------------------------------------------------------- paper, Table 1 and 2 (spdem.targets)
PAPER_R_SUB = PAPER.sub_particle_radius  # m
PAPER_R_AGG = PAPER.bed_agglomerate_radius  # m (bed agglomerates)
PAPER_DENSITY = PAPER.density  # kg/m3
PAPER_KN = PAPER.normal_stiffness  # N/m
PAPER_RNB = PAPER.normal_bond_strength  # N
PAPER_RTB = PAPER.tangential_bond_strength  # N
PAPER_MU = PAPER.sliding_friction
PAPER_DT = PAPER.time_step  # s (decks use the dt rule below)
TABLE2 = dict(PAPER.table2)
# the log-linear fit of Table 2's three softened points (made here, not in the paper)
FIT_SLOPE = -0.52  # 1/C, ln f = FIT_SLOPE (T - FIT_T0)
FIT_T0 = 31.0  # C, softening start of the fit
T_RANGE = (30.0, 39.0)


def _model_constant(name: str, source: Path) -> float:
    """A constant of the model's keyword table; never a silent default."""
    try:
        return model_keywords(source).constant(name)
    except KeywordTableError as exc:
        raise SceneError(
            "checkout", f"the scenes' time-step rule must be read from the model it belongs to: {exc}"
        ) from None


def dt_crit_coeff(source: Path = MODEL_TABLE) -> float:
    """C in the model's dt_crit = C exp(-D zeta) sqrt(m_min/k_max), read from the plugin's table."""
    return _model_constant("dt_crit_coeff", source)


def damping_stability(source: Path = MODEL_TABLE) -> float:
    """D in the model's dt_crit = C exp(-D zeta) sqrt(m_min/k_max), read from the plugin's table."""
    return _model_constant("damping_stability", source)


# ---------------------------------------------------------------- temperature
def temperature_factor(temperature: float, allow_extrapolation: bool = False) -> tuple[float, str]:
    """(f, source) for a temperature in C: Table 2 exactly, else the log-linear fit."""
    t = float(temperature)
    if not math.isfinite(t):
        raise SceneError("temperature", f"must be a number in C, got {temperature!r}")
    for t2, f in TABLE2.items():
        if abs(t - t2) < 1e-9:
            return f, f"Table 2 ({t2:g} C)"
    lo, hi = T_RANGE
    if not (lo <= t <= hi) and not allow_extrapolation:
        raise SceneError(
            "temperature",
            f"{t:g} C is outside the paper's range [{lo:g}, {hi:g}] C (Table 2 and its fit); "
            "set allow_extrapolation=true to use the fit ln f = -0.52 (T - 31 C) there",
        )
    f = min(1.0, math.exp(FIT_SLOPE * (t - FIT_T0)))
    return f, f"fit ln f = {FIT_SLOPE:g} (T - {FIT_T0:g} C), capped at 1"


# ---------------------------------------------------------------- scales and material
@dataclass(frozen=True)
class Material:
    """Sub-particle parameters at the base temperature (30 C, f = 1) for one scale."""

    scale: str
    sub_per_radius: float  # agglomerate radius (5.5 mm) / r_sub
    r_sub: float  # m
    density: float  # kg/m3
    kn: float  # N/m
    kt: float  # N/m
    rnb: float  # N
    rtb: float  # N
    mu: float
    length_factor: float  # s = r_sub / 0.55 mm

    @property
    def mass(self) -> float:
        return self.density * 4.0 / 3.0 * math.pi * self.r_sub**3

    def as_dict(self) -> dict:
        d = asdict(self)
        d["mass"] = self.mass
        return d


def material(
    scale: str = "reduced",
    sub_per_radius: float | None = None,
    kt_ratio: float = 2.0 / 7.0,
    kn: float | None = None,
    rnb: float | None = None,
    rtb: float | None = None,
    mu: float | None = None,
) -> Material:
    """Table 1 at the paper's scale or rescaled to coarser sub-particles (see module doc);
    ``kn``, ``rnb``, ``rtb``, ``mu`` (at 30 C) replace the rule's values where given (a
    calibrated parameter set)."""
    if scale not in ("paper", "reduced"):
        raise SceneError("scale", f"must be 'paper' or 'reduced', got {scale!r}")
    if scale == "paper":
        spr = PAPER_R_AGG / PAPER_R_SUB
        if sub_per_radius is not None and abs(float(sub_per_radius) - spr) > 1e-9:
            raise SceneError("sub_per_radius", f"is fixed at {spr:g} for scale=paper; use scale=reduced to change it")
    else:
        spr = 5.0 if sub_per_radius is None else float(sub_per_radius)
        if not (2.0 <= spr <= 10.0):
            raise SceneError("sub_per_radius", f"must be in [2, 10] (agglomerate radius / r_i), got {spr:g}")
    if not (0.0 < kt_ratio <= 1.0):
        raise SceneError("kt_ratio", f"must be in (0, 1] (K_T / K_N), got {kt_ratio:g}")
    r_sub = PAPER_R_AGG / spr
    s = r_sub / PAPER_R_SUB
    for name, value in (("kn", kn), ("rnb", rnb), ("rtb", rtb)):
        if value is not None and not value > 0:
            raise SceneError(name, f"must be > 0, got {value:g}")
    if mu is not None and not mu >= 0:
        raise SceneError("mu", f"must be >= 0, got {mu:g}")
    kn = PAPER_KN * s if kn is None else float(kn)
    return Material(
        scale=scale,
        sub_per_radius=spr,
        r_sub=r_sub,
        density=PAPER_DENSITY,
        kn=kn,
        kt=kt_ratio * kn,
        rnb=PAPER_RNB * s**2 if rnb is None else float(rnb),
        rtb=PAPER_RTB * s**2 if rtb is None else float(rtb),
        mu=PAPER_MU if mu is None else float(mu),
        length_factor=s,
    )


def gamman_for_restitution(e: float, kn: float, mass: float) -> float:
    """Mass-scaled damping gamman (1/s) giving restitution e for two equal spheres."""
    if not (0.0 < e <= 1.0):
        raise SceneError("restitution", f"must be in (0, 1], got {e:g}")
    if e == 1.0:
        return 0.0
    le = math.log(e)
    zeta = -le / math.sqrt(math.pi**2 + le**2)
    m_eff = mass / 2.0
    return 2.0 * zeta * math.sqrt(kn / m_eff)


def damping_ratio(e: float) -> float:
    le = math.log(e)
    return -le / math.sqrt(math.pi**2 + le**2)


# ---------------------------------------------------------------- time step
@dataclass(frozen=True)
class PairCoefficients:
    """A type pair's coefficients at a temperature factor f (the paper's Table 2)."""

    kn: float  # N/m
    kt: float  # N/m
    rnb: float  # N
    rtb: float  # N
    mu: float
    gamman: float  # 1/s (mass-scaled), gammat alike


def at_factor(mat: Material, gamman: float, factor: float, mu: float | None = None) -> PairCoefficients:
    """The temperature rule, the one statement of it on the Python side: K_N, K_T, R_NB, R_TB and mu
    times f (Table 2), the dashpots times sqrt(f) (the damping ratio unchanged). The contact model
    applies the same rule to the bonded pairs at run time (``coefficients()`` in
    plugin/normal_model_hooke_bond.h, with dampingFollowsTemperature); the decks print it for the wall
    pairs (hooke/stiffness has no factor of its own) and the time-step rule reads its stiffness.
    ``mu``: another friction than the material's (the packing and settling stages)."""
    return PairCoefficients(
        factor * mat.kn,
        factor * mat.kt,
        factor * mat.rnb,
        factor * mat.rtb,
        factor * (mat.mu if mu is None else mu),
        gamman * math.sqrt(factor),
    )


def k_max(mat: Material, factor: float) -> float:
    """The stiffest spring at factor f: normal, or tangential on a sphere's rotation (2.5 K_T), as the model's."""
    c = at_factor(mat, 0.0, factor)
    return max(c.kn, 2.5 * c.kt)


def dt_scale(mat: Material, factor: float) -> float:
    """sqrt(m_min / k_max) at temperature factor ``factor`` (s)."""
    return math.sqrt(mat.mass / k_max(mat, factor))


def dt_limit(mat: Material, factor: float, zeta: float = 0.0) -> float:
    """Stability limit (s): the model's dt_crit, lowered for the contact damping ratio zeta.

    Measured here (a free bonded 63-sub-particle agglomerate, 40,000 steps, gap 0.001):
    without damping it stays whole at 0.29 sqrt(m/k); with restitution 0.5 (zeta 0.215)
    bonds break from 0.19 (0.18 holds), with 0.3 (zeta 0.34) from 0.14 (0.12 holds).
    dt_crit exp(-2.6 zeta) stays below those: 0.172 and 0.124 sqrt(m/k)."""
    return dt_crit_coeff() * dt_scale(mat, factor) * math.exp(-damping_stability() * zeta)


def choose_timestep(
    mat: Material,
    factor: float,
    dt_factor: float = 0.1,
    timestep: float | None = None,
    what: str = "timestep",
    zeta: float = 0.0,
) -> float:
    """The deck's time step: dt_factor sqrt(m/k), or a user value checked against the limit."""
    limit = dt_limit(mat, factor, zeta)
    if timestep is not None:
        dt = float(timestep)
        if not (dt > 0.0):
            raise SceneError(what, f"must be > 0 s, got {timestep!r}")
        if dt > limit:
            raise SceneError(
                what,
                f"{dt:g} s exceeds the stability limit {limit:.4g} s = {dt_crit_coeff():g} sqrt(m_min/k_max) "
                f"exp(-{damping_stability():g} zeta) (m_min {mat.mass:.4g} kg, k_max {k_max(mat, factor):.4g} N/m at "
                f"temperature factor {factor:g}, damping ratio {zeta:.3g}); use {what} <= {limit:.4g} s "
                f"(default {0.1 * dt_scale(mat, factor):.4g} s)",
            )
        return dt
    top = dt_crit_coeff() * math.exp(-damping_stability() * zeta)
    if not (0.0 < dt_factor <= top):
        raise SceneError(
            "dt_factor",
            f"must be in (0, {top:.3g}] (dt / sqrt(m_min/k_max); the stability limit at "
            f"damping ratio {zeta:.3g}), got {dt_factor:g}",
        )
    return dt_factor * dt_scale(mat, factor)


def shape_volume(shape: str, radius: float, length: float = 0.0) -> float:
    """Volume of the agglomerate's envelope: a sphere of ``radius``, or a cylinder of ``radius`` and ``length``."""
    return 4.0 / 3.0 * math.pi * radius**3 if shape == "sphere" else math.pi * radius**2 * length


def sub_particles_for(volume: float, r_sub: float, packing_fraction: float) -> int:
    """Number of sub-particles of radius r_sub filling ``volume`` at ``packing_fraction``."""
    check_packing_fraction(packing_fraction)
    return max(2, int(round(packing_fraction * volume / (4.0 / 3.0 * math.pi * r_sub**3))))


def check_packing_fraction(phi: float, name: str = "packing_fraction") -> None:
    if not (0.0 < phi <= 0.74):
        raise SceneError(name, f"must be in (0, 0.74] (0.74 is the densest sphere packing), got {phi:g}")
