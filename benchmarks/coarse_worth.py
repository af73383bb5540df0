#!/usr/bin/env python3
"""The coarse model's headline numbers over seeds, with what each costs (issue 28 item 6).

For each seed s, a calibrated reduced set (default ``reduced5``) is measured the way the demo
measures it, with everything random drawn from s: the smooth templates made again at the set's
resolution and envelope offset with construction seed s (seed 1 is the shipped library's), the
bond strengths drawn with ``strength_seed`` s, the bed deposited with ``seed`` s. Then:
the tensile test and the compression (spdem.studies.specimens: the calibration's settings),
the bed settled (bed_generation), softened to ``--temperature`` (bed_ramp) and loaded at each
``--load`` to steady state (bed_compression). Every LIGGGHTS run on one rank, one at a time; the
CPU time of each (the children's user + system time from ``getrusage``) is recorded beside its
numbers, so the costs are ratios measured in one call. Finished runs are kept (``done.json`` /
numbers.json) and not run again: a call with more seeds adds to the table.

Usage: benchmarks/coarse_worth.py [--set reduced5] [--seeds 1 2 3] [--temperature 35]
       [--load 0.5 --load 1.4 --load 2.8] [--out results/coarse_worth]
       [--md docs/validation/coarse_worth_reduced5.md]
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(Path(__file__).resolve().parent))
from run_cost import cpu_children, mean_sd  # noqa: E402


def _timed(record: Path, work):  # type: ignore[no-untyped-def]
    """``work()``'s result and the CPU seconds of the processes it ran, both kept in ``record``
    (a finished step is read back, not run again)."""
    if record.is_file():
        return json.loads(record.read_text())
    c0, t0 = cpu_children(), time.time()
    result = work()
    out = {"result": result, "cpu": round(cpu_children() - c0, 2), "wall": round(time.time() - t0, 2)}
    record.write_text(json.dumps(out, indent=1) + "\n")
    return out


def _run(d: Path) -> None:
    """Run one directory on one rank (resumed if interrupted); a failure is an error."""
    from spdem.running.runner import run_dir

    r = run_dir(d, nprocs=1, timeout=7200)
    if not r.ok:
        raise RuntimeError(f"{d} failed: {r.message}")


def _run_all(dirs: list[Path]) -> None:
    for d in dirs:
        _run(d)


def _settled(bed: Path) -> dict:
    """Run the bed (unless done) and return its numbers."""
    from spdem.measurements.run_numbers import bed_numbers

    _run(bed)
    return bed_numbers(bed)["numbers"]


def measure_seed(out: Path, set_name: str, seed: int, temperature: float, loads: list[float]) -> dict:
    """Specimens, bed and loaded beds of one seed, each with its CPU seconds."""
    from spdem.measurements.run_numbers import bed_case
    from spdem.scenes.render import render
    from spdem.scenes.sets import load_set, template_key
    from spdem.scenes.template_library import TEMPLATE_SPECS, make_smooth_templates
    from spdem.studies.specimens import measure_specimens
    from spdem.studies.sweep import render_stages

    ps = load_set(set_name)
    spr = float(ps.parameters["sub_per_radius"])
    d = out / f"seed{seed}"
    tdir = d / "templates"
    tdir.mkdir(parents=True, exist_ok=True)
    if not (tdir / "made.json").is_file():
        made = make_smooth_templates(
            "reduced", spr, install=False, out=tdir, seed=seed, envelope=float(ps.meta.get("envelope", 0.0))
        )
        (tdir / "made.json").write_text(json.dumps(made, indent=1, default=str) + "\n")
    templates = {template_key(s["shape"], s["radius"]): tdir / f"{name}.txt" for name, s in TEMPLATE_SPECS.items()}
    values = {"set": set_name, "strength_seed": seed}
    spec = _timed(d / "specimens_cost.json", lambda: measure_specimens(d / "specimens", values, templates))
    bed = d / "bed_generation"
    if not (bed / "done.json").is_file():
        render("bed_generation", {**values, "seed": seed, "template": str(templates["sphere_R5_5mm"])}, bed)
    bed_cost = _timed(d / "bed_cost.json", lambda: _settled(bed))
    stages = render_stages(
        "bed_compression", {"bed": str(bed)}, {"temperature": [temperature], "load": loads}, d / "loads"
    )
    ramp_cost = _timed(d / "ramp_cost.json", lambda: _run_all(stages[0]))
    finals = {}
    for ld in stages[1]:
        c = _timed(ld / "cost.json", lambda ld=ld: _run(ld))
        case = bed_case(ld)
        finals[f"{case['load']:g}"] = dict(final=case["final"], steady=case["steady"], cpu=c["cpu"])
    return dict(
        seed=seed,
        specimens=spec["result"],
        specimens_cpu=spec["cpu"],
        bed=bed_cost["result"],
        bed_cpu=bed_cost["cpu"],
        ramp_cpu=ramp_cost["cpu"],
        loads=finals,
    )


def table(rows: list[dict], set_name: str, temperature: float, loads: list[float], command: str) -> str:
    """One row per seed and the mean +- sample standard deviation."""
    from spdem.studies.structure import NUMBERS

    lk = [f"{x:g}" for x in loads]
    head = (
        "| seed | tensile max (kPa) | strain at max (%) | yield (kPa) | elongation (%) | plateau (kPa) "
        "| whole at 40 % | bed initial porosity | "
        + " | ".join(f"{temperature:g} C {x} kPa final" for x in lk)
        + " | CPU s: specimens | bed | ramp | loads |"
    )
    fmt = {
        "tensile_max": (1e-3, ".0f"),
        "tensile_strain_at_max": (100, ".2f"),
        "tensile_yield": (1e-3, ".0f"),
        "tensile_elongation": (100, ".2f"),
        "compression_plateau": (1e-3, ".0f"),
        "compression_whole": (1, ".3f"),
    }

    def cells(pick) -> list[str]:  # type: ignore[no-untyped-def]
        out = []
        for k in NUMBERS:
            scale, f = fmt[k]
            out.append(pick(lambda r, k=k, scale=scale: _scaled(r["specimens"].get(k), scale), f))
        out.append(pick(lambda r: r["bed"].get("porosity"), ".4f"))
        out += [pick(lambda r, x=x: r["loads"].get(x, {}).get("final"), ".4f") for x in lk]
        out.append(pick(lambda r: r["specimens_cpu"], ".0f"))
        out.append(pick(lambda r: r["bed_cpu"], ".0f"))
        out.append(pick(lambda r: r["ramp_cpu"], ".0f"))
        out.append(pick(lambda r: sum(v["cpu"] for v in r["loads"].values()), ".0f"))
        return out

    lines = [
        f"# The coarse model over seeds: set `{set_name}`",
        "",
        f"Set `{set_name}` over seeds (templates, strengths and the bed's deposit drawn from the seed; "
        f"seed 1 = the shipped templates). `{command}` (one rank, one LIGGGHTS run at a time; CPU = the "
        "LIGGGHTS processes' user + system time).",
        "",
        head,
        "|" + "---|" * (head.count("|") - 1),
    ]
    for r in rows:
        lines.append(f"| {r['seed']} | " + " | ".join(cells(lambda get, f, r=r: _one(get(r), f))) + " |")
    if len(rows) > 1:
        lines.append("| mean +- sd | " + " | ".join(cells(lambda get, f: mean_sd([get(r) for r in rows], f))) + " |")
    unsteady = [f"seed {r['seed']} {x} kPa" for r in rows for x, v in r["loads"].items() if not v["steady"]]
    lines += ["", f"Not steady at the end: {', '.join(unsteady) if unsteady else 'none'}."]
    return "\n".join(lines) + "\n"


def _scaled(x: float | None, s: float) -> float | None:
    return None if x is None else x * s


def _one(x: float | None, f: str) -> str:
    return "-" if x is None or not math.isfinite(x) else format(x, f)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--set", default="reduced5", help="a calibrated reduced set (smooth templates)")
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    ap.add_argument("--temperature", type=float, default=35.0)
    ap.add_argument("--load", type=float, action="append", default=[], help="kPa, repeatable (default 0.5 1.4 2.8)")
    ap.add_argument("--out", type=Path, default=ROOT / "results" / "coarse_worth")
    ap.add_argument("--md", type=Path, default=ROOT / "docs" / "validation" / "coarse_worth_reduced5.md")
    args = ap.parse_args()
    loads = args.load or [0.5, 1.4, 2.8]
    sys.path.insert(0, str(ROOT / "postprocess"))
    args.out.mkdir(parents=True, exist_ok=True)
    rows = []
    for seed in args.seeds:
        rows.append(measure_seed(args.out, args.set, seed, args.temperature, loads))
        print(json.dumps(rows[-1]), flush=True)
    (args.out / "coarse_worth.json").write_text(json.dumps(rows, indent=1) + "\n")
    command = " ".join(["benchmarks/coarse_worth.py", *sys.argv[1:]])
    text = table(rows, args.set, args.temperature, loads, command)
    print(text)
    args.md.parent.mkdir(parents=True, exist_ok=True)
    args.md.write_text(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
