"""The scene context: what a scene hands its template (``ctx`` in templates/*.j2), the contract
between the Python that computes every number and the templates that only print them.

``SceneContext`` holds the fields every scene has (material, temperature factor, damping, time
step, the bond laws' pair_style words, the effects, the output intervals); each scene module
defines its subclass with its own fields (``TensileContext``, ...). The manifest records the
context (``manifest_context``): every field but the parameter values, the shown parameters and
the input files, the common fields first, then the scene's own in the order its class declares
them, then the effects and the output intervals.
"""

from __future__ import annotations

from collections import OrderedDict
from collections.abc import Callable
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import Any

from spdem.scenes.material import Material

# set by Scene.finish after the scene's own fields (a scene that sets one of them itself
# declares it among its own, where the manifest then lists it)
TAIL = ("effects", "thermo_every", "dump_every", "restart_every")
NOT_IN_MANIFEST = ("shown_params", "set_about", "values", "inputs")
Input = Path | str | Callable[[Path], Any]  # a file to copy, or a function that writes it


@dataclass(kw_only=True)
class SceneContext:
    """The fields of every scene's context (spdem.scenes.scene.Scene.common, Scene.finish)."""

    scene: str
    title: str
    template: str
    scale: str
    mat: Material  # the sub-particle material at 30 C (f = 1)
    factor: float  # temperature factor f (Table 2 or its fit)
    factor_source: str
    temperature: float  # C
    restitution: float
    gamman: float  # 1/s, mass-scaled normal damping of a sub-particle pair
    zeta: float  # its damping ratio
    rolling_factor: float
    twisting_factor: float
    shear_yield: bool
    bond_reference: str
    strength_weibull: float
    strength_seed: int
    pair_laws: str  # the optional laws' pair_style keywords ('' when all are off)
    seeds: list[int]
    skin: float  # m, neighbour skin
    wall_factor: float = 1.0  # the walls' stiffness factor
    wall_mu: float | None = None  # the walls' friction (None: the sub-particles')
    extra: dict[str, bool] = field(default_factory=lambda: dict(gravity=False, walls=False))
    effects_all: bool = False
    processors: str = ""  # a processors grid ('' : LIGGGHTS' own)
    dt_crit: float  # s, the stability limit at the factor
    parameter_set: dict | None  # the set's record (name, sha256, fitted_to) or None
    dt: float  # s
    effects: dict[str, str] = field(default_factory=OrderedDict)  # what the deck switches on, for its header
    thermo_every: int = 0
    dump_every: int = 0
    restart_every: int = 0
    shown_params: dict[str, str] = field(default_factory=OrderedDict)
    set_about: list[str] = field(default_factory=list)  # the header's lines on the parameter set
    values: dict[str, Any] = field(default_factory=dict)  # the resolved parameter values
    inputs: dict[str, Input] = field(default_factory=dict)  # the files the deck reads, by name in the run directory

    def manifest_context(self) -> dict[str, Any]:
        """The fields the manifest records, in its order (module notes)."""
        common = [f.name for f in fields(SceneContext) if f.name not in TAIL + NOT_IN_MANIFEST]
        own: list[str] = []
        for cls in reversed(type(self).__mro__):
            if issubclass(cls, SceneContext) and cls is not SceneContext:
                own += [n for n in cls.__dict__.get("__annotations__", {}) if n not in own and n not in common]
        order = common + own + [n for n in TAIL if n not in own]
        return {n: getattr(self, n) for n in order if n not in NOT_IN_MANIFEST}
