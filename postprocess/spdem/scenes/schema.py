"""The scenes' parameter schema: ``Param`` (a parameter's default, kind, bounds, unit and help,
and its parsing and checking) and ``COMMON``, the parameters every scene takes; each scene
module adds its own (``Scene.params``). ``LAW_PARAMETERS`` are the optional bond laws'.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from spdem.checkout import MODEL_TABLE
from spdem.model_keywords import KeywordTableError, model_keywords
from spdem.scenes.errors import SceneError

try:  # the model's keyword table: names and defaults of the pair_style keywords
    MODEL = model_keywords(MODEL_TABLE)
except KeywordTableError as exc:
    raise SceneError("checkout", str(exc)) from None


@dataclass(frozen=True)
class Param:
    default: Any
    help: str
    kind: str = "float"  # float | int | bool | str | choice | path | floats
    choices: tuple = ()
    minimum: float | None = None  # inclusive
    positive: bool = False  # > 0
    nonneg: bool = False  # >= 0
    unit: str = ""

    def parse(self, name: str, value: Any) -> Any:
        if value is None:
            return None
        k = self.kind
        try:
            if k == "float":
                v = float(value)
                if not math.isfinite(v):
                    raise ValueError
            elif k == "int":
                v = int(float(value))
                if float(value) != v:
                    raise ValueError
            elif k == "bool":
                if isinstance(value, bool):
                    v = value
                elif str(value).lower() in ("1", "true", "yes", "on"):
                    v = True
                elif str(value).lower() in ("0", "false", "no", "off"):
                    v = False
                else:
                    raise ValueError
            elif k == "floats":
                if isinstance(value, (list, tuple)):
                    v = [float(x) for x in value]
                else:
                    v = [float(x) for x in str(value).replace(";", ",").split(",") if x.strip()]
            elif k in ("str", "path", "choice"):
                v = str(value)
            else:  # pragma: no cover
                raise AssertionError(k)
        except (TypeError, ValueError):
            raise SceneError(name, f"expected a {k} value, got {value!r}") from None
        if k == "choice" and v not in self.choices:
            raise SceneError(name, f"must be one of {', '.join(self.choices)}, got {v!r}")
        nums = v if k == "floats" else ([v] if k in ("float", "int") else [])
        for x in nums:
            if self.positive and not x > 0:
                raise SceneError(name, f"must be > 0{(' ' + self.unit) if self.unit else ''}, got {x:g}")
            if self.nonneg and x < 0:
                raise SceneError(
                    name,
                    f"must be >= 0{(' ' + self.unit) if self.unit else ''} (negative values are not allowed), got {x:g}",
                )
            if self.minimum is not None and x < self.minimum:
                raise SceneError(name, f"must be >= {self.minimum:g}, got {x:g}")
        return v


COMMON: dict[str, Param] = {
    "set": Param(
        None,
        "parameter set: a name in sets/ (e.g. paper, reduced5) or a set file; its values are the "
        "defaults of every other parameter and the templates (spdem.scenes.sets)",
        "str",
    ),
    "scale": Param(
        "reduced",
        "paper: Table 1 sizes; reduced: coarser sub-particles, stiffness and strength rescaled",
        "choice",
        ("paper", "reduced"),
    ),
    "sub_per_radius": Param(
        None, "reduced scale: agglomerate radius (5.5 mm) / sub-particle radius (default 5)", positive=True
    ),
    "temperature": Param(
        30.0, "temperature (C): Table 2 at 30/35/37/39 C, else the fit ln f = -0.52 (T - 31)", unit="C"
    ),
    "allow_extrapolation": Param(False, "allow temperatures outside [30, 39] C (fit extrapolated)", "bool"),
    "restitution": Param(0.5, "normal restitution coefficient of a sub-particle pair (sets gamman)", positive=True),
    "kt_ratio": Param(2.0 / 7.0, "K_T / K_N", positive=True),
    "kn": Param(None, "K_N at 30 C (N/m; default: Table 1, rescaled to the scale)", positive=True, unit="N/m"),
    "rnb": Param(None, "R_NB at 30 C (N; default: Table 1, rescaled to the scale)", positive=True, unit="N"),
    "rtb": Param(None, "R_TB at 30 C (N; default: Table 1, rescaled to the scale)", positive=True, unit="N"),
    "mu": Param(None, "sliding friction mu at 30 C (default: Table 1, 0.04)", nonneg=True),
    "dt_factor": Param(
        0.1,
        "time step / sqrt(m_min/k_max) (the model refuses > 0.3 exp(-2.6 zeta): 0.17 with restitution 0.5, 0.12 with 0.3)",
        positive=True,
    ),
    "timestep": Param(None, "explicit time step (s), checked against the stability limit", positive=True, unit="s"),
    "bond_gap": Param(
        None,
        "bonds form where distance <= (1 + bond_gap)(r_i + r_j) (default: from the template, else 0.001: touching within 0.1 % of r_i + r_j)",
        nonneg=True,
    ),
    "bond_reference": Param(
        "formation",
        "a bond's rest length: formation: the distance it formed at (stress-free, bondReferenceFormation on); "
        "contact: r_i + r_j (the model's default), so a bond formed across a gap starts in tension "
        "K_N (d - r_i - r_j) and one beyond R_NB / K_N of its gap breaks at once",
        "choice",
        choices=("formation", "contact"),
    ),
    "shear_yield": Param(
        True,
        "bonds slip back to F_T = mu F_N beyond the shear limit (eq. 5 read literally, bondShearYield) "
        "and break only in tension; false: they break in shear too (the model's default)",
        "bool",
    ),
    "strength_weibull": Param(
        MODEL.default("strength_weibull"),
        "bond strength scatter: Weibull modulus m of the bonds' R_NB, R_TB factor (unit mean; "
        "bondStrengthWeibull); 0: every bond has R_NB, R_TB",
        nonneg=True,
    ),
    "strength_seed": Param(
        int(MODEL.default("strength_seed")), "seed of the bond strength draw (bondStrengthSeed)", "int", nonneg=True
    ),
    "creep_time": Param(
        MODEL.default("creep_time"),
        "bond creep: Maxwell time tau0 at 30 C (s; bondCreepTime; 0: no creep; at least 100 contact "
        "times, docs/validation.md)",
        nonneg=True,
        unit="s",
    ),
    "creep_exponent": Param(
        MODEL.default("creep_exponent"),
        "bond creep: tau = tau0 f^q with the temperature factor f (bondCreepExponent q)",
    ),
    "creep_yield": Param(
        MODEL.default("creep_yield"),
        "bond creep: only the force beyond this fraction of the bond's strength flows (bondCreepYield)",
        nonneg=True,
    ),
    "creep_shear_yield": Param(
        None,
        "bond creep: the tangential spring flows beyond this fraction of R_TB "
        "(bondCreepShearYield; default: creep_yield)",
        nonneg=True,
    ),
    "creep_stress_exponent": Param(
        MODEL.default("creep_stress_exponent"),
        "bond creep: Norton exponent n, rate (X/eta)(X/(w R_NB))^(n-1) of the force X "
        "beyond yield (bondCreepStressExponent; 1: linear)",
        positive=True,
    ),
    "creep_hardening": Param(
        MODEL.default("creep_hardening"),
        "bond creep: the normal yield force rises by this x K_N x the crept length (linear "
        "hardening, bondCreepHardening; 0: none)",
        nonneg=True,
    ),
    "creep_max_stretch": Param(
        MODEL.default("creep_max_stretch"),
        "bond creep: a bond crept beyond (1 + this) of its formed length breaks (bondCreepMaxStretch)",
        positive=True,
    ),
    "creep_min_length": Param(
        MODEL.default("creep_min_length"),
        "bond creep: a rest length never creeps below this fraction of the formed length "
        "(bondCreepMinLength; 1: compression does not creep)",
        positive=True,
    ),
    "adhesion": Param(
        MODEL.default("adhesion"),
        "sub-particles of an agglomerate that touch again (necking, closing cracks) bond at r_i + r_j (bondAdhesion)",
        "bool",
    ),
    "adhesion_age": Param(
        MODEL.default("adhesion_age"), "adhesion: after touching this long (s; adhesionAge)", nonneg=True, unit="s"
    ),
    "adhesion_strength": Param(
        MODEL.default("adhesion_strength"),
        "adhesion: the new bond's strength, a fraction of R_NB and R_TB (adhesionStrength)",
        positive=True,
    ),
    "rolling_factor": Param(MODEL.default("rolling_factor"), "bond rolling stiffness K_N a^2 x this", nonneg=True),
    "twisting_factor": Param(MODEL.default("twisting_factor"), "bond twisting stiffness K_T a^2 x this", nonneg=True),
    "seed": Param(1, "random seed index (insertion positions, orientations)", "int", nonneg=True),
    "thermo_every": Param(None, "thermo / table output interval (steps; default: the scene's)", "int", positive=True),
    "effects_all": Param(
        False, "the 'everything on' comparison deck: gravity, box walls, dumps and thermo every 100 steps", "bool"
    ),
}

# the parameters of the optional bond laws (creep, adhesion), in COMMON's order: the material a
# bed carries into its loaded runs and what a fitted set records
LAW_PARAMETERS = tuple(k for k in COMMON if k.startswith(("creep_", "adhesion")))
