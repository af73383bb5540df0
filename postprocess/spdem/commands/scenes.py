"""Command line: ``python -m spdem.scenes {list,render,run,sweep,templates,calibrate,effects,demo} ...``.

Examples::

    python -m spdem.scenes list                      # scenes and what each one switches on
    python -m spdem.scenes list tensile              # its parameters, defaults and help
    python -m spdem.scenes render tensile --out runs/tensile --set pull_speed=0.05
    python -m spdem.scenes render tensile --out runs/tensile --run --np 2
    python -m spdem.scenes run runs/tensile          # run (or resume) a rendered directory
    python -m spdem.scenes sweep bed_compression --out runs/sweep --set bed=runs/bed \\
        --vary temperature=35,37,39 --vary load=0.5,1.4,2.8 --np 1 --jobs 2
    python -m spdem.scenes sweep ... --np 16 --executor slurm --partition batch --time-limit 2:00:00
    python -m spdem.scenes sweep --status runs/sweep # pending, running, done, failed per point
    python -m spdem.scenes templates --scale reduced # (re)make templates/agglomerates/
    python -m spdem.scenes effects --out runs/effects   # saving against an 'everything on' deck
    python -m spdem.scenes calibrate --fitted-set mine --resolution 5 --trials 150
    python -m spdem.scenes demo --reduced-set reduced5 --set-bed max_time=0.1

Words: ``--set NAME=VALUE`` (and ``--set-bed``, ``--set-load`` in the demo) gives a scene
parameter a value; a flag ending in ``-set`` (``--reduced-set``, ``--paper-set``,
``--creep-set``, ``--fitted-set``) names a parameter set (sets/NAME.toml). A set is given to
one scene as its parameter ``set``: ``--set set=NAME``.

Bad input (unknown scene or parameter, a negative load, an impossible packing fraction,
a missing template file, a time step above the stability limit, ...) prints one line
``spdem.scenes: error: parameter 'NAME': ...`` and exits with code 2.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from spdem.running.executors import LocalExecutor, add_arguments, format_status, make_executor, status
from spdem.running.runner import (
    StageStart,
    end_children,
    install_signal_handlers,
    resume_hint,
    run_dir,
    run_many,
    summary,
)
from spdem.running.stages import run_stages
from spdem.scenes.errors import SceneError
from spdem.scenes.recipes import RECIPES
from spdem.scenes.registry import SCENES, get_scene
from spdem.scenes.render import render, render_text
from spdem.scenes.template_library import make_smooth_templates
from spdem.studies.calibrate import calibrate, check_set_name
from spdem.studies.demo import demo
from spdem.studies.effects import effects_saving
from spdem.studies.structure import recipe_templates, run_study
from spdem.studies.structure_report import write_structure_report
from spdem.studies.sweep import render_stages
from spdem.studies.templates import make_templates


def _pairs(items: list[str] | None, what: str) -> dict[str, str]:
    out: dict[str, str] = {}
    for item in items or []:
        if "=" not in item:
            raise SceneError(what, f"expected NAME=VALUE, got {item!r}")
        k, v = item.split("=", 1)
        out[k.strip()] = v.strip()
    return out


def _vary(items: list[str] | None) -> dict[str, list[str]]:
    return {k: [x for x in v.split(",") if x != ""] for k, v in _pairs(items, "vary").items()}


def _parse_vary_values(scene: str, vary: dict[str, list[str]]) -> dict[str, list[Any]]:
    spec = get_scene(scene).all_params()
    out: dict[str, list[Any]] = {}
    for k, vals in vary.items():
        if k not in spec:
            raise SceneError(k, f"unknown parameter for scene '{scene}' (known: {', '.join(sorted(spec))})")
        if not vals:
            raise SceneError(k, "no values given to vary")
        out[k] = [spec[k].parse(k, x) for x in vals]
    return out


def cmd_list(args: argparse.Namespace) -> int:
    if args.scene:
        sc = get_scene(args.scene)
        print(f"{sc.name}: {sc.title}\n")
        for k, p in sorted(sc.all_params().items()):
            d = p.default if not isinstance(p.default, float) else f"{p.default:g}"
            ch = f" [{'|'.join(p.choices)}]" if p.choices else ""
            print(f"  {k:<20} default {d!s:<14} {p.help}{ch}")
        return 0
    for name, sc in SCENES.items():
        print(f"{name:<16} {sc.title}")
        try:
            vals = {"bed": args.bed} if name == "bed_compression" else {}
            if name != "bed_compression" or args.bed:
                _, ctx = render_text(name, vals)
                for k, v in ctx.effects.items():
                    print(f"    {k:<14} {v}")
        except SceneError as exc:
            print(f"    (effects need inputs: {exc})")
    return 0


def cmd_render(args: argparse.Namespace) -> int:
    values = _pairs(args.set, "set")
    deck = render(args.scene, values, Path(args.out))
    print(f"rendered {deck}")
    if args.run:
        r = run_dir(Path(args.out), nprocs=args.np, timeout=args.timeout, force=True, progress=not args.quiet)
        print(summary([r]))
        return 0 if r.ok else 1
    return 0


def cmd_run(args: argparse.Namespace) -> int:
    dirs = [Path(d) for d in args.rundirs]
    if len(dirs) == 1:
        res = [
            run_dir(
                dirs[0],
                nprocs=args.np,
                timeout=args.timeout,
                force=args.force,
                launcher=args.launcher,
                srun_mpi=args.srun_mpi,
                progress=not args.quiet,
            )
        ]
    elif args.launcher != "mpirun":
        raise SceneError("launcher", f"--launcher {args.launcher} runs one directory (one Slurm task), got {len(dirs)}")
    else:
        res = run_many(dirs, nprocs=args.np, jobs=args.jobs, timeout=args.timeout)
    print(summary(res))
    return 0 if all(r.ok for r in res) else 1


def cmd_sweep(args: argparse.Namespace) -> int:
    if args.status:
        print(format_status(Path(args.status), status(Path(args.status))))
        return 0
    if not args.scene or not args.out:
        raise SceneError("sweep", "give a scene and --out (or --status DIR for the state of a sweep)")
    base = _pairs(args.set, "set")
    vary = _parse_vary_values(args.scene, _vary(args.vary))
    ex = None
    if args.executor != "local":  # options and sbatch checked before anything is rendered
        ex = make_executor(args, job_name=f"spdem-{Path(args.out).resolve().name}")
        ex.check(args.np, submit=not args.dry_run)
    stages = render_stages(args.scene, base, vary, Path(args.out))
    print(
        f"{sum(len(s) for s in stages)} run directories under {args.out}"
        + (
            f" in {len(stages)} stages (softening ramps first, then the loads branching from them)"
            if len(stages) > 1
            else ""
        )
    )
    if ex is not None:
        return _sweep_on(args, ex, stages)
    if args.dry_run:
        for st in stages:
            for d in st:
                print(f"  {d}")
        return 0
    return _sweep_stages(args, LocalExecutor(), stages, wait=True)


def _sweep_stages(args: argparse.Namespace, ex: Any, stages: list[list[Path]], wait: bool) -> int:
    """The sweep's stages through the executor (spdem.running.stages): this machine, or Slurm
    (each submission printed as it is made; the summary after waiting, if asked)."""

    def submitted(s: StageStart, nstages: int) -> None:
        sub = s.submission
        if sub:
            print(
                f"stage {sub['stage']}: {len(sub['tasks'])} of {len(sub['dirs'])} points submitted as job array "
                f"{sub['job_id']}"
                + (f" (starts after job {', '.join(sub['after'])} finished)" if sub["after"] else "")
                + f": {sub['script']}",
                flush=True,
            )

    names = ["softening ramps", "loads"] if len(stages) > 1 else None
    run = run_stages(
        stages,
        ex,
        Path(args.out),
        nprocs=args.np,
        jobs=args.jobs,
        timeout=args.timeout,
        names=names,
        desc=f"{args.scene} sweep",
        wait=wait,
        on_stage=submitted,
    )
    if ex.name != "local" and not run.submissions:
        print("nothing submitted: every point has finished or is queued already")
    if run.results is None:
        print(f"follow with: python -m spdem.scenes sweep --status {args.out}")
        return 0
    print(summary(run.results))
    return 0 if run.ok else 1


def _sweep_on(args: argparse.Namespace, ex: Any, stages: list[list[Path]]) -> int:
    """A sweep through a batch scheduler (spdem.running.executors, slurm): write the scripts only
    (--dry-run), or submit (and wait, --wait)."""
    if args.dry_run:
        names = ["softening ramps", "loads"] if len(stages) > 1 else None
        scripts = ex.write_scripts(stages, Path(args.out), nprocs=args.np, timeout=args.timeout, names=names)
        print("scripts (not submitted): " + ", ".join(str(p) for p in scripts))
        return 0
    return _sweep_stages(args, ex, stages, wait=args.wait)


def cmd_templates(args: argparse.Namespace) -> int:
    if args.structure not in ("smooth", "packed"):
        made = recipe_templates(Path(args.work), args.structure, args.seed, args.scale, args.sub_per_radius)
        for m in made.values():
            m.pop("profile")
    elif args.structure == "smooth":
        made = make_smooth_templates(
            args.scale,
            sub_per_radius=args.sub_per_radius,
            install=not args.no_install,
            out=Path(args.work),
            seed=args.seed,
            shell_fill=args.shell_fill,
            envelope=args.envelope,
        )
    else:
        made = make_templates(
            args.scale,
            Path(args.work),
            nprocs=args.np,
            jobs=args.jobs,
            sub_per_radius=args.sub_per_radius,
            install=not args.no_install,
        )
    for name, m in made.items():
        print(f"{name}: {json.dumps(m)}")
    return 0


def cmd_calibrate(args: argparse.Namespace) -> int:
    check_set_name(args.fitted_set, force=args.force)  # before anything is made
    out = Path(args.out or f"results/calibrate/{args.fitted_set}")
    enqueue = json.loads(Path(args.enqueue).read_text()) if args.enqueue else None
    executor = make_executor(args, job_name=f"spdem-calibrate-{args.fitted_set}") if args.executor != "local" else None
    if executor is not None:
        executor.check(1)
    s = calibrate(
        args.fitted_set,
        args.resolution,
        args.trials,
        out,
        jobs=args.jobs,
        seed=args.seed,
        bed=not args.no_bed,
        envelope=args.envelope,
        progress=not args.no_progress,
        enqueue=enqueue,
        enqueue_file=args.enqueue,
        executor=executor,
        laws=tuple(args.laws),
        force=args.force,
        envelope_of=args.envelope_of,
        recipe=args.recipe,
    )
    print(
        f"set {s['set']}: best trial {s['best_trial']} of {s['trials']}, score {s['score']:.3g}; "
        f"table {out / 'trials.md'}, plot {out / 'trials.png'}"
    )
    return 0


def cmd_effects(args: argparse.Namespace) -> int:
    res = effects_saving(Path(args.out), scene=args.scene, repeats=args.repeats, nprocs=args.np)
    print(json.dumps(res, indent=1))
    return 0


def cmd_structure(args: argparse.Namespace) -> int:
    values = ({"set": args.set} if args.set != "none" else {}) | _pairs(args.set_value, "set-value")
    run_study(Path(args.out), args.recipes, args.seeds, values, jobs=args.jobs)
    print(f"table: {write_structure_report(Path(args.out), Path(args.report) if args.report else None)}")
    return 0


def cmd_demo(args: argparse.Namespace) -> int:
    return demo(
        Path(args.out),
        work=Path(args.work),
        loads=args.loads,
        temperatures=args.temperatures,
        extra_temperatures=args.extra_temperatures,
        extra_loads=args.extra_loads,
        nprocs=args.np,
        jobs=args.jobs,
        budget=args.budget,
        reduced_set=args.reduced_set,
        paper_set=args.paper_set,
        creep_set=args.creep_set,
        bed_values={"max_time": args.bed_max_time, **_pairs(args.set_bed, "set-bed")},
        load_values={"max_time": args.load_max_time, **_pairs(args.set_load, "set-load")},
    )


QUIET = (
    "no progress line (by default a single run shows its simulated time or strain against its limit on "
    "stderr: updated in place on a terminal, else a line every 30 s)"
)


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(
        prog="python -m spdem.scenes", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    sub = ap.add_subparsers(dest="cmd", required=True)

    p = sub.add_parser("list", help="scenes and their effects, or one scene's parameters")
    p.add_argument("scene", nargs="?", help="show this scene's parameters")
    p.add_argument("--bed", help="bed_generation run directory (to show bed_compression's effects)")
    p.set_defaults(func=cmd_list)

    p = sub.add_parser("render", help="render one scene into a run directory (deck, inputs, manifest.json)")
    p.add_argument("scene")
    p.add_argument("--out", required=True, help="run directory")
    p.add_argument("--set", "-s", action="append", metavar="NAME=VALUE", help="parameter value (repeatable)")
    p.add_argument("--run", action="store_true", help="run it after rendering")
    p.add_argument("--np", type=int, default=1, help="MPI ranks (default 1)")
    p.add_argument("--timeout", type=float, default=None, help="seconds")
    p.add_argument("--quiet", "-q", action="store_true", help=QUIET)
    p.set_defaults(func=cmd_render)

    p = sub.add_parser("run", help="run (or resume) rendered run directories")
    p.add_argument("rundirs", nargs="+")
    p.add_argument("--np", type=int, default=1, help="MPI ranks per run")
    p.add_argument("--jobs", type=int, default=1, help="runs at the same time")
    p.add_argument("--timeout", type=float, default=None)
    p.add_argument("--force", action="store_true", help="run again even if finished")
    p.add_argument(
        "--launcher",
        default="mpirun",
        choices=("mpirun", "srun"),
        help="what starts the ranks: mpirun (default) or srun (inside a Slurm allocation)",
    )
    p.add_argument("--srun-mpi", default="pmix", metavar="TYPE", help="with --launcher srun: srun --mpi=TYPE")
    p.add_argument(
        "--quiet", "-q", action="store_true", help=QUIET + " (one run directory; several show a bar of runs)"
    )
    p.set_defaults(func=cmd_run)

    p = sub.add_parser("sweep", help="one run directory per combination; run them (resumable)")
    p.add_argument("scene", nargs="?")
    p.add_argument("--out", help="folder of the run directories")
    p.add_argument("--set", "-s", action="append", metavar="NAME=VALUE", help="fixed parameter (repeatable)")
    p.add_argument(
        "--vary", "-v", action="append", metavar="NAME=V1,V2,...", help="varied parameter (repeatable: a grid)"
    )
    p.add_argument("--np", type=int, default=1, help="MPI ranks per run")
    p.add_argument("--jobs", type=int, default=1, help="runs at the same time")
    p.add_argument("--timeout", type=float, default=None, help="seconds per run")
    p.add_argument("--dry-run", action="store_true", help="render only (--executor slurm: and write the scripts)")
    p.add_argument("--status", metavar="DIR", help="show the state of every point of the sweep in DIR and exit")
    add_arguments(p)
    p.set_defaults(func=cmd_sweep)

    p = sub.add_parser("templates", help="make the agglomerate templates (sphere 5.5 mm, 7.5 mm, cylinder) for a scale")
    p.add_argument("--scale", default="reduced", choices=("reduced", "paper"))
    p.add_argument("--sub-per-radius", type=float, default=None)
    p.add_argument("--work", default="results/templates", help="where the agglomerate runs go")
    p.add_argument("--np", type=int, default=1)
    p.add_argument("--jobs", type=int, default=2)
    p.add_argument("--no-install", action="store_true", help="do not copy into templates/agglomerates/")
    p.add_argument(
        "--structure",
        default="packed",
        choices=RECIPES,
        help="packed: the agglomerate scene's body-force packing (LIGGGHTS); smooth: a shell on R - r_i "
        "and a random interior (spdem.scenes.envelope, Python only); gas, shell_packed: the other recipes "
        "of docs/structure.md (Python only, written to --work, not installed)",
    )
    p.add_argument("--seed", type=int, default=1, help="smooth, gas, shell_packed: random seed of the construction")
    p.add_argument("--shell-fill", type=float, default=1.0, help="smooth: fraction of the densest shell (0, 1]")
    p.add_argument(
        "--envelope", type=float, default=0.0, help="smooth: the shell's tops at R + this many r_i (coarse resolutions)"
    )
    p.set_defaults(func=cmd_templates)

    p = sub.add_parser(
        "calibrate", help="fit a parameter set at a resolution to the paper's numbers (optuna, resumable)"
    )
    p.add_argument(
        "--fitted-set",
        required=True,
        metavar="NAME",
        help="name of the set written to sets/NAME.toml (an existing one is refused without --force)",
    )
    p.add_argument(
        "--force",
        action="store_true",
        help="write the study's best trial over an existing sets/NAME.toml (e.g. a shipped set regenerated "
        "by make calibrate, or a study resumed with more trials)",
    )
    p.add_argument(
        "--resolution", type=float, required=True, help="sub-particle radii per agglomerate radius (10: the paper's)"
    )
    p.add_argument(
        "--trials", type=int, default=150, help="trials of the bond-parameter study (in all, counting resumed ones)"
    )
    p.add_argument("--jobs", type=int, default=2, help="trials at the same time (one core each)")
    p.add_argument(
        "--out", default=None, help="study folder (default results/calibrate/NAME): study.db, trials/, tables, plot"
    )
    p.add_argument("--seed", type=int, default=1, help="sampler seed")
    env = p.add_mutually_exclusive_group()
    env.add_argument("--envelope", type=float, default=None, help="skip the bed stage: use this envelope offset (r_i)")
    env.add_argument(
        "--envelope-of",
        default=None,
        metavar="SET",
        help="skip the bed stage: use the envelope offset of the parameter set SET (sets/SET.toml); "
        "the new set lists the bed's porosity as fitted when SET does",
    )
    p.add_argument("--no-bed", action="store_true", help="skip the bed stage (envelope 0)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument(
        "--laws",
        nargs="*",
        default=[],
        choices=["creep", "bingham", "hardening"],
        help="extra bond laws searched too (creep: tau0, yield 0-0.5, max stretch of hooke_bond's creep; "
        "bingham: the same with the yield 0.3-0.9; hardening: a short tau, yield 0.1-0.6 and the "
        "linear hardening); default: none",
    )
    p.add_argument(
        "--enqueue",
        default=None,
        help="JSON file: a list of trial parameter dicts to try first "
        "(names as in trials.csv, e.g. kn_factor, strength_weibull)",
    )
    p.add_argument(
        "--recipe",
        default="smooth",
        choices=list(RECIPES),
        help="the templates' structure (docs/structure.md); smooth: the bed stage fits its envelope offset; "
        "another: its seed-1 templates as built, no bed stage",
    )
    add_arguments(p)
    p.set_defaults(func=cmd_calibrate)

    p = sub.add_parser("effects", help="wall-time ratio of a scene's deck against its 'everything on' deck")
    p.add_argument("--out", required=True)
    p.add_argument("--scene", default="tensile")
    p.add_argument("--repeats", type=int, default=2)
    p.add_argument("--np", type=int, default=1)
    p.set_defaults(func=cmd_effects)

    p = sub.add_parser(
        "structure", help="the structure study: templates by recipe and seed, tested as specimens (resumable)"
    )
    p.add_argument("--out", required=True, help="study folder (re-used: finished points are kept)")
    p.add_argument("--recipes", nargs="+", default=list(RECIPES), choices=list(RECIPES))
    p.add_argument("--seeds", nargs="+", type=int, default=[1, 2, 3], help="packed: seed 1 only (shipped)")
    p.add_argument(
        "--set",
        default="table1",
        help="parameter set of the specimens (default table1: nothing fitted; none: the scale's defaults)",
    )
    p.add_argument("--set-value", action="append", default=[], metavar="NAME=VALUE", help="a scene value on top")
    p.add_argument("--jobs", type=int, default=2, help="specimen pairs at a time")
    p.add_argument("--report", default=None, help="folder of the table and pictures (default: --out)")
    p.set_defaults(func=cmd_structure)

    p = sub.add_parser("demo", help="the reduced-scale reproduction end to end (scripts/demo.sh)")
    p.add_argument("--out", default="results/demo", help="results folder")
    p.add_argument("--work", default="results/demo/runs", help="run directories")
    p.add_argument(
        "--reduced-set",
        default="reduced5",
        metavar="NAME",
        help="parameter set of the reduced scale and of the bed (calibrated at its resolution)",
    )
    p.add_argument(
        "--paper-set",
        default=None,
        metavar="NAME",
        help="parameter set of the paper-scale specimens (default: table1, the paper's Table 1 "
        "with nothing fitted, so the column is predicted; paper_fitted: the open choices fitted)",
    )
    p.add_argument(
        "--creep-set",
        default=None,
        metavar="NAME",
        help="parameter set of a third specimen column, the reduced scale with its "
        "bonds' creep fitted (default: reduced5_visco where shipped; '': none); "
        "the bed keeps --reduced-set",
    )
    p.add_argument("--temperatures", type=float, nargs="+", default=[35.0])
    p.add_argument("--loads", type=float, nargs="+", default=[0.0, 0.5, 1.4, 2.8, 4.7])
    p.add_argument(
        "--extra-temperatures",
        type=float,
        nargs="*",
        default=[37.0, 39.0],
        help="run these too if the time budget allows",
    )
    p.add_argument("--extra-loads", type=float, nargs="*", default=[1.4], help="loads of the extra temperatures")
    p.add_argument("--np", type=int, default=2, help="cores (MPI ranks are not used: runs share the cores)")
    p.add_argument("--jobs", type=int, default=2, help="concurrent runs")
    p.add_argument("--budget", type=float, default=1140.0, help="seconds; extra temperatures only if they fit")
    p.add_argument(
        "--bed-max-time", type=float, default=0.15, help="bed settling time cap (s) before the final rest check"
    )
    p.add_argument("--load-max-time", type=float, default=0.2, help="longest loaded time of a bed compression (s)")
    p.add_argument("--set-bed", action="append", metavar="NAME=VALUE", help="a bed_generation parameter (repeatable)")
    p.add_argument("--set-load", action="append", metavar="NAME=VALUE", help="a bed_compression parameter (repeatable)")
    p.set_defaults(func=cmd_demo)
    return ap


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    install_signal_handlers()
    try:
        return args.func(args)
    except SceneError as exc:
        print(f"spdem.scenes: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        end_children()
        print(resume_hint("Ctrl-C (exit 130)"), file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
