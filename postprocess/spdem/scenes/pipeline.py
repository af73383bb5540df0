"""Multi-run jobs: the agglomerate templates, the effects comparison and the demo pipeline.

``demo`` (``python -m spdem.scenes demo``, called by scripts/demo.sh) runs the reduced
scale end to end: agglomerate templates (sphere 5.5 mm, sphere 7.5 mm, tensile
cylinder) -> tensile and compression tests -> bed generation -> bed compression at 35 C
for three loads (and 37, 39 C if the time budget allows) -> the effects comparison ->
post-processing (``analysis.postprocess``) into one results folder.
"""

from __future__ import annotations

import json
import shutil
import sys
import time
from pathlib import Path
from typing import Any

from .errors import SceneError
from .render import render
from .runner import render_sweep, run_dir, run_many, summary
from .scenes import library_template
from .spheres import measure, read_spheres

TEMPLATE_SPECS = {
    "sphere_R5.5mm": dict(shape="sphere", radius=5.5e-3),
    "sphere_R7.5mm": dict(shape="sphere", radius=7.5e-3),
    "cylinder_R5.5mm": dict(shape="cylinder", radius=5.5e-3, length=0.077),
}


def measure_agglomerate(rundir: Path) -> dict[str, Any]:
    """Packing fraction and coordination of a finished agglomerate run (see spheres.py)."""
    rundir = Path(rundir)
    man = json.loads((rundir / "manifest.json").read_text())
    ctx = man["context"]
    sf = read_spheres(rundir / "agglomerate.txt")
    intact = None
    dump = rundir / "formed.dump"
    if dump.is_file():
        from spdem.dump import read_dump
        fr = read_dump(dump)[-1]
        intact = fr.column("f_intactBonds")
    m = measure(sf.xyz, sf.r, ctx["shape"], ctx["bond_gap"], intact, ctx["radius"],
                ctx["length"] if ctx["shape"] == "cylinder" else None)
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


def make_templates(scale: str, work: Path, nprocs: int = 1, jobs: int = 2, sub_per_radius: float | None = None,
                   install: bool = True, names: list[str] | None = None, extra: dict | None = None) -> dict[str, dict]:
    """Run the agglomerate scene for each template; measure; optionally install them."""
    work = Path(work)
    dirs = {}
    for name, spec in TEMPLATE_SPECS.items():
        if names and name not in names:
            continue
        values = {"scale": scale, **spec, **(extra or {})}
        if sub_per_radius is not None:
            values["sub_per_radius"] = sub_per_radius
        d = work / name
        if not (d / "done.json").is_file():
            render("agglomerate", values, d)
        dirs[name] = d
    res = run_many(list(dirs.values()), nprocs=nprocs, jobs=jobs, desc="agglomerates")
    bad = [r for r in res if not r.ok]
    if bad:
        raise SceneError("agglomerate", "template run failed:\n" + summary(bad))
    made = {}
    for name, d in dirs.items():
        m = measure_agglomerate(d)
        made[name] = m
        if install:
            spec = TEMPLATE_SPECS[name]
            dst = library_template(scale, spec["shape"], spec["radius"], sub_per_radius if scale == "reduced" else None)
            dst.parent.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(d / "agglomerate.txt", dst)
            m["installed"] = str(dst)
    return made


def make_smooth_templates(scale: str, sub_per_radius: float | None = None, install: bool = True,
                          out: Path | None = None, seed: int = 1, shell_fill: float = 1.0,
                          names: list[str] | None = None, envelope: float = 0.0) -> dict[str, dict]:
    """The smooth-envelope templates (spdem.scenes.envelope): shell on R - r_i, random
    interior, the paper's sub-particle counts (packing fraction 0.5) and coordinations."""
    import math
    import numpy as np
    from . import params as P
    from .envelope import smooth_agglomerate
    from .spheres import write_spheres
    mat = P.material(scale, sub_per_radius)
    made = {}
    for name, spec in TEMPLATE_SPECS.items():
        if names and name not in names:
            continue
        shape, radius, length = spec["shape"], spec["radius"], spec.get("length", 0.0)
        vol = 4.0 / 3.0 * math.pi * radius**3 if shape == "sphere" else math.pi * radius**2 * length
        n = P.sub_particles_for(vol, mat.r_sub, 0.5)
        a = smooth_agglomerate(shape, radius, mat.r_sub, n, length, seed=seed, shell_fill=shell_fill, envelope=envelope)
        xyz = a.xyz - a.xyz.mean(0) if shape == "cylinder" else a.xyz
        dst = (library_template(scale, shape, radius, sub_per_radius if scale == "reduced" else None, "smooth")
               if install else Path(out or ".") / f"{name}.txt")
        dst.parent.mkdir(parents=True, exist_ok=True)
        r = np.full(len(xyz), mat.r_sub)
        write_spheres(dst, xyz, r, [
            f"# spdem agglomerate template: {shape}, {scale} scale, radius {radius:g} m"
            + (f", length {length:g} m" if shape == "cylinder" else "") + f", r_i {mat.r_sub:g} m",
            f"# sub-particles {len(xyz)} nominal packing fraction 0.5 bondGap {a.bond_gap:.6g} coordination {a.coordination:.6g}",
            f"# x y z r (m), centre of mass at the origin{', axis along x' if shape == 'cylinder' else ''}; "
            f"structure smooth: shell of {a.n_shell} with tops at R + {envelope:g} r_i (shell_fill {shell_fill:g}), random interior, seed {seed} "
            "(python -m spdem.scenes templates --structure smooth)"])
        m = measure(xyz, r, shape, a.bond_gap, None, radius, length if shape == "cylinder" else None).as_dict()
        m.update(bond_gap=a.bond_gap, n_shell=a.n_shell, envelope=envelope, template=str(dst))
        made[name] = m
    return made


def effects_saving(out: Path, scene: str = "tensile", repeats: int = 2, nprocs: int = 1,
                   values: dict | None = None) -> dict[str, Any]:
    """Wall time of the scene's deck against its 'everything on' deck (effects_all=true),
    measured alternately in the same call; returns the ratios (never absolute claims)."""
    out = Path(out)
    base = dict(values or {})
    if scene == "tensile":
        base.setdefault("strain_max", 0.03)
    elif scene == "compression":
        base.setdefault("strain_max", 0.1)
    lean = out / "lean"
    full = out / "everything_on"
    render(scene, base, lean)
    render(scene, {**base, "effects_all": True}, full)
    times: dict[str, list[dict]] = {"lean": [], "everything_on": []}
    for _ in range(repeats):
        for key, d in (("lean", lean), ("everything_on", full)):
            r = run_dir(d, nprocs=nprocs, force=True)
            if not r.ok:
                raise SceneError("effects", f"{d} failed: {r.message}")
            times[key].append(dict(wall=r.wall, loop=r.loop_time))
    def mean(key: str, what: str) -> float:
        return sum(t[what] for t in times[key]) / len(times[key])
    res = dict(scene=scene, parameters=base, repeats=repeats, nprocs=nprocs, runs=times,
               ratio_loop_time=mean("everything_on", "loop") / mean("lean", "loop"),
               ratio_wall_time=mean("everything_on", "wall") / mean("lean", "wall"),
               note="everything_on / lean; wall times measured alternately in the same call")
    (out / "effects.json").write_text(json.dumps(res, indent=1) + "\n")
    return res


def _log(msg: str) -> None:
    print(f"[demo {time.strftime('%H:%M:%S')}] {msg}", file=sys.stderr, flush=True)


def demo(out: Path, work: Path, loads: list[float], temperatures: list[float], extra_temperatures: list[float],
         extra_loads: list[float], nprocs: int = 2, jobs: int = 2, budget: float = 1200.0,
         bed_values: dict | None = None, scale_values: dict | None = None, load_values: dict | None = None) -> int:
    """The reduced-scale pipeline end to end; returns 0 if every run succeeded."""
    from .analysis import postprocess

    t0 = time.time()
    out, work = Path(out), Path(work)
    out.mkdir(parents=True, exist_ok=True)
    work.mkdir(parents=True, exist_ok=True)
    sv = dict(scale_values or {"scale": "reduced"})
    timing: dict[str, float] = {}
    failures: list[str] = []

    def stage(name: str, t: float) -> None:
        timing[name] = round(time.time() - t, 1)
        _log(f"{name}: {timing[name]} s (total {time.time() - t0:.0f} s)")

    # 1. agglomerate templates
    t = time.time()
    made = make_templates(sv["scale"], work / "agglomerates", nprocs=1, jobs=jobs,
                          sub_per_radius=sv.get("sub_per_radius"), install=False)
    stage("agglomerates", t)
    tpl = {k: v["template"] for k, v in made.items()}

    # 2. tensile and compression
    t = time.time()
    dirs = []
    for scene, key in (("tensile", "cylinder_R5.5mm"), ("compression", "sphere_R7.5mm")):
        d = work / scene
        if not (d / "done.json").is_file():
            render(scene, {**sv, "template": tpl[key]}, d)
        dirs.append(d)
    res = run_many(dirs, nprocs=1, jobs=jobs, desc="specimens")
    failures += [str(r.rundir) for r in res if not r.ok]
    stage("tensile+compression", t)

    # 3. bed generation
    t = time.time()
    bed = work / "bed_generation"
    if not (bed / "done.json").is_file():
        render("bed_generation", {**sv, "template": tpl["sphere_R5.5mm"], **(bed_values or {})}, bed)
    r = run_dir(bed, nprocs=nprocs)
    stage("bed_generation", t)
    if not r.ok:
        _log(f"bed generation failed: {r.message}")
        failures.append(str(bed))
    else:
        # 4. bed compression sweep
        t = time.time()
        base = {**sv, "bed": str(bed), **(load_values or {})}
        sweep_dir = work / "bed_compression"
        dirs = render_sweep("bed_compression", base, {"temperature": temperatures, "load": loads}, sweep_dir)
        # single-rank runs, all at once: with 3 runs on 2 cores the work is shared evenly
        # (finished in 3/2 of one run) instead of two rounds (2 runs, then 1 with a core idle)
        res = run_many(dirs, nprocs=1, jobs=max(jobs, len(dirs)), desc="bed compression")
        _log("bed compression:\n" + summary(res))
        failures += [str(x.rundir) for x in res if not x.ok]
        stage("bed_compression", t)
        # 5. more temperatures if they fit
        if extra_temperatures:
            # core-seconds of one run (the runs above shared `jobs` cores), then n runs at once
            per_run = max((x.wall for x in res if not x.skipped), default=0.0) * min(1.0, jobs / max(1, len(dirs)))
            n = len(extra_temperatures) * len(extra_loads)
            need = per_run * max(1.0, n / max(1, jobs))
            left = budget - (time.time() - t0) - 120.0
            if need <= left:
                t = time.time()
                dirs = render_sweep("bed_compression", base, {"temperature": extra_temperatures, "load": extra_loads}, sweep_dir)
                res = run_many(dirs, nprocs=1, jobs=max(jobs, len(dirs)), desc="bed compression (more T)")
                _log("bed compression (more temperatures):\n" + summary(res))
                failures += [str(x.rundir) for x in res if not x.ok]
                stage("bed_compression_more_T", t)
            else:
                _log(f"skipping {extra_temperatures} C: about {need:.0f} s needed, {left:.0f} s left in the budget")
                timing["bed_compression_more_T_skipped_need_s"] = round(need, 1)

    # 6. effects: lean deck against 'everything on'
    t = time.time()
    try:
        eff = effects_saving(work / "effects", "tensile", repeats=1, nprocs=1,
                             values={**sv, "template": tpl["cylinder_R5.5mm"]})
    except SceneError as exc:
        _log(f"effects comparison failed: {exc}")
        eff = None
    stage("effects", t)

    # 7. post-processing
    t = time.time()
    (out / "timing.json").write_text(json.dumps(dict(timing=timing, failures=failures, nprocs=nprocs, jobs=jobs), indent=1) + "\n")
    try:
        postprocess(work, out, effects=eff)
    except Exception as exc:  # noqa: BLE001 - report, keep the runs
        _log(f"post-processing failed: {type(exc).__name__}: {exc}")
        failures.append("postprocess")
        import traceback
        traceback.print_exc()
    stage("postprocess", t)
    timing["total"] = round(time.time() - t0, 1)
    (out / "timing.json").write_text(json.dumps(dict(timing=timing, failures=failures, nprocs=nprocs, jobs=jobs), indent=1) + "\n")
    if (out / "summary.json").is_file():
        from .analysis import summary_markdown
        (out / "summary.md").write_text(summary_markdown(json.loads((out / "summary.json").read_text()), out / "timing.json"))
    _log(f"done in {timing['total']} s; failures: {failures or 'none'}")
    return 0 if not failures else 1
