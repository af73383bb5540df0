"""The agglomerate templates: the shipped library (templates/agglomerates/), the three the
scenes need (``TEMPLATE_SPECS``: sphere 5.5 mm, sphere 7.5 mm, the tensile cylinder), the
smooth-envelope ones made in Python (``make_smooth_templates``, spdem.scenes.envelope) and the
measure of a finished agglomerate run (``measure_agglomerate``). The packed templates need
LIGGGHTS runs: spdem.studies.templates.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from spdem.checkout import TEMPLATE_DIR
from spdem.readers.dump import read_dump
from spdem.scenes.envelope import smooth_agglomerate
from spdem.scenes.errors import SceneError
from spdem.scenes.material import material, shape_volume, sub_particles_for
from spdem.scenes.spheres import measure, read_spheres, write_spheres
from spdem.targets import PAPER

LIBRARY = TEMPLATE_DIR / "agglomerates"
TEMPLATE_SPECS = {
    f"sphere_R{PAPER.bed_agglomerate_radius * 1e3:g}mm": dict(shape="sphere", radius=PAPER.bed_agglomerate_radius),
    f"sphere_R{PAPER.compression_radius * 1e3:g}mm": dict(shape="sphere", radius=PAPER.compression_radius),
    f"cylinder_R{PAPER.tensile_radius * 1e3:g}mm": dict(
        shape="cylinder", radius=PAPER.tensile_radius, length=PAPER.tensile_length
    ),
}


def library_template(
    scale: str, shape: str, radius: float, spr: float | None = None, structure: str = "packed"
) -> Path:
    """Path of the shipped sphere file for a scale, shape and structure (templates/agglomerates/):
    ``packed`` (the agglomerate scene's body-force packing) or ``smooth`` (spdem.scenes.envelope)."""
    tag = "paper" if scale == "paper" else f"reduced{(spr or 5.0):g}"
    if structure not in ("packed", "smooth"):
        raise SceneError("structure", f"must be packed or smooth, got {structure!r}")
    suffix = "" if structure == "packed" else "_smooth"
    return LIBRARY / f"{shape}_{tag}{suffix}_R{radius * 1e3:g}mm.txt"


def measure_agglomerate(rundir: Path) -> dict[str, Any]:
    """Packing fraction and coordination of a finished agglomerate run (see spheres.py)."""
    rundir = Path(rundir)
    man = json.loads((rundir / "manifest.json").read_text())
    ctx = man["context"]
    sf = read_spheres(rundir / "agglomerate.txt")
    intact = None
    dump = rundir / "formed.dump"
    if dump.is_file():
        fr = read_dump(dump)[-1]
        intact = fr.column("f_intactBonds")
    m = measure(
        sf.xyz,
        sf.r,
        ctx["shape"],
        ctx["bond_gap"],
        intact,
        ctx["radius"],
        ctx["length"] if ctx["shape"] == "cylinder" else None,
    )
    out = m.as_dict()
    text = (rundir / "run.out").read_text(errors="replace") if (rundir / "run.out").is_file() else ""
    for line in text.splitlines():
        if line.startswith("RELAXED"):
            w = line.split()
            out["broken_after_relax"] = float(w[w.index("broken") + 1])
    out["bond_gap"] = ctx["bond_gap"]
    out["template"] = str(rundir / "agglomerate.txt")
    (rundir / "agglomerate.json").write_text(json.dumps(out, indent=1) + "\n")
    return out


def write_template(
    path: Path,
    xyz: np.ndarray,
    r_sub: float,
    shape: str,
    scale: str,
    radius: float,
    length: float,
    bond_gap: float,
    coordination: float,
    structure: str,
) -> None:
    """Write a template made in Python: its sub-particles (all of radius ``r_sub``) under the three
    header lines spheres.read_spheres reads back (shape, scale, bondGap, coordination);
    ``structure``: how it was built and by which command."""
    comments = [
        f"# spdem agglomerate template: {shape}, {scale} scale, radius {radius:g} m"
        + (f", length {length:g} m" if shape == "cylinder" else "")
        + f", r_i {r_sub:g} m",
        f"# sub-particles {len(xyz)} nominal packing fraction 0.5 bondGap {bond_gap:.6g} coordination {coordination:.6g}",
        f"# x y z r (m), centre of mass at the origin{', axis along x' if shape == 'cylinder' else ''}; "
        f"structure {structure}",
    ]
    write_spheres(path, xyz, np.full(len(xyz), r_sub), comments)


def make_smooth_templates(
    scale: str,
    sub_per_radius: float | None = None,
    install: bool = True,
    out: Path | None = None,
    seed: int = 1,
    shell_fill: float = 1.0,
    names: list[str] | None = None,
    envelope: float = 0.0,
) -> dict[str, dict]:
    """The smooth-envelope templates (spdem.scenes.envelope): shell on R - r_i, random
    interior, the paper's sub-particle counts (packing fraction 0.5) and coordinations."""
    mat = material(scale, sub_per_radius)
    made = {}
    for name, spec in TEMPLATE_SPECS.items():
        if names and name not in names:
            continue
        shape, radius, length = spec["shape"], spec["radius"], spec.get("length", 0.0)
        n = sub_particles_for(shape_volume(shape, radius, length), mat.r_sub, 0.5)
        a = smooth_agglomerate(shape, radius, mat.r_sub, n, length, seed=seed, shell_fill=shell_fill, envelope=envelope)
        xyz = a.xyz - a.xyz.mean(0) if shape == "cylinder" else a.xyz
        dst = (
            library_template(scale, shape, radius, sub_per_radius if scale == "reduced" else None, "smooth")
            if install
            else Path(out or ".") / f"{name}.txt"
        )
        dst.parent.mkdir(parents=True, exist_ok=True)
        write_template(
            dst,
            xyz,
            mat.r_sub,
            shape,
            scale,
            radius,
            length,
            a.bond_gap,
            a.coordination,
            f"smooth: shell of {a.n_shell} with tops at R + {envelope:g} r_i (shell_fill {shell_fill:g}), "
            f"random interior, seed {seed} (python -m spdem.scenes templates --structure smooth)",
        )
        r = np.full(len(xyz), mat.r_sub)
        m = measure(xyz, r, shape, a.bond_gap, None, radius, length if shape == "cylinder" else None).as_dict()
        m.update(bond_gap=a.bond_gap, n_shell=a.n_shell, envelope=envelope, template=str(dst))
        made[name] = m
    return made
