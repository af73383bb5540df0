#!/usr/bin/env python3
"""Settled as rigid bodies, then bonded, against settled bonded (issue 29 item 2).

For each seed, the default bed_generation (reduced scale, 136 agglomerates, placement=deposit)
is rendered twice, ``settle=bonded`` (the default) and ``settle=rigid``, and each is run on one
rank, one after the other (one LIGGGHTS process at a time): the CPU time of each run (the
LIGGGHTS process's user + system time, from ``getrusage`` of the children, so the ratio is
measured in the same call on the same machine), its wall time, the initial porosity (the BED
line, bed_state.txt) and whether it ended at rest. With ``--load`` (kPa, repeatable) each bed
is then loaded at ``--temperature`` (default 35 C) by bed_compression and its final porosity
reported. Finished run directories (done.json) are kept and not run again: a call with more
seeds adds to the table (their CPU times are those measured when they ran). An interrupted run
(Ctrl-C, SIGTERM, ``--timeout``) resumes from its restart files on the next call, its CPU time
summed over the calls (cost.json). The paper's bed: ``--set set=table1 --set restart_time=0.005
--np 2`` (hours: over several calls).

Usage: benchmarks/bed_settle_compare.py [--seeds 1 2 3] [--load 1.4] [--temperature 35] [--np 1]
       [--out results/bed_settle_compare] [--md benchmarks/results/bed_settle_compare.md]
       [--set key=value ...]   (extra bed_generation values for both, e.g. for a quick check)
       [--rigid-set key=value ...]   (for the rigid runs only, e.g. rigid_relax=brief)
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(Path(__file__).resolve().parent))
from run_cost import cpu_children, mean_sd  # noqa: E402

SETTLES = ("bonded", "rigid")


def _value(text: str) -> str | float | int:
    for conv in (int, float):
        try:
            return conv(text)
        except ValueError:
            pass
    return text


def _bed_line(run_out: str) -> dict[str, float]:
    """The last ``BED time ...`` line of a bed_generation log, as numbers."""
    lines = [ln for ln in run_out.splitlines() if ln.startswith("BED time ")]
    if not lines:
        return {}
    words = lines[-1].split()[1:]
    return {words[i]: float(words[i + 1]) for i in range(0, len(words) - 1, 2)}


def _at_rest(run_out: str) -> bool:
    """The bed's own rest line (not the rigid phase's RIGID_SETTLED)."""
    lines = [ln for ln in run_out.splitlines() if ln.startswith("SETTLED ")]
    return bool(lines) and lines[-1].startswith("SETTLED at rest")


def _run(d: Path, timeout: float, nprocs: int = 1) -> dict:
    """Run one directory (unless done), resuming it from its restart files when an earlier call
    was interrupted, and record in cost.json its CPU and wall time summed over the calls that ran
    it (``calls``; an interrupted call's time is recorded too, so a paper-scale bed run over
    several sessions is costed whole)."""
    from spdem.running.runner import RunResult, run_dir

    cost = d / "cost.json"
    prev = json.loads(cost.read_text()) if cost.is_file() else {}
    if (d / "done.json").is_file() and prev:
        return prev
    c0, t0 = cpu_children(), time.time()
    r = RunResult(d, -15, 0.0, message="interrupted: this call was stopped")
    try:
        r = run_dir(d, nprocs=nprocs, timeout=timeout)
    finally:
        info = dict(
            ok=r.ok,
            cpu=round(prev.get("cpu", 0.0) + cpu_children() - c0, 2),
            wall=round(prev.get("wall", 0.0) + time.time() - t0, 2),
            loop_time=prev.get("loop_time", 0.0) + r.loop_time,
            message=r.message,
            calls=prev.get("calls", 1 if prev else 0) + 1,
            nprocs=nprocs,
        )
        cost.write_text(json.dumps(info, indent=1) + "\n")
    return info


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seeds", type=int, nargs="+", default=[1])
    ap.add_argument("--load", type=float, action="append", default=[], help="kPa (repeatable); none: beds only")
    ap.add_argument("--temperature", type=float, default=35.0)
    ap.add_argument("--out", type=Path, default=ROOT / "results" / "bed_settle_compare")
    ap.add_argument("--md", type=Path, default=ROOT / "benchmarks" / "results" / "bed_settle_compare.md")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="extra bed_generation values")
    ap.add_argument(
        "--rigid-set",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="extra values for the rigid runs only (e.g. rigid_relax=brief)",
    )
    ap.add_argument("--timeout", type=float, default=3600.0, help="s per call of one run (it resumes on the next call)")
    ap.add_argument("--np", type=int, default=1, help="MPI ranks per run")
    args = ap.parse_args()

    sys.path.insert(0, str(ROOT / "postprocess"))
    from spdem.running.runner import install_signal_handlers

    install_signal_handlers()  # SIGTERM ends the LIGGGHTS runs and still writes their cost.json
    from spdem.measurements.run_numbers import bed_case
    from spdem.scenes.render import render

    extra = {k: _value(v) for k, v in (s.split("=", 1) for s in args.set)}
    extra_rigid = {k: _value(v) for k, v in (s.split("=", 1) for s in args.rigid_set)}
    rows = []
    for seed in args.seeds:
        row: dict = {"seed": seed}
        for settle in SETTLES:
            d = args.out / f"seed{seed}" / settle
            if not (d / "manifest.json").is_file():  # rendered once: an interrupted run resumes
                render(
                    "bed_generation",
                    {**extra, **(extra_rigid if settle == "rigid" else {}), "seed": seed, "settle": settle},
                    d,
                )
            info = _run(d, args.timeout, args.np)
            text = (d / "run.out").read_text(errors="replace") if (d / "run.out").is_file() else ""
            bed = _bed_line(text)
            row[settle] = dict(
                info,
                porosity=bed.get("porosity"),
                time=bed.get("time"),
                intact=bed.get("intact"),
                broken=bed.get("broken"),
                at_rest=_at_rest(text),
                dir=str(d),
            )
            print(f"seed {seed} {settle}: {row[settle]}", flush=True)
            for load in args.load:
                ld = args.out / f"seed{seed}" / f"{settle}_T{args.temperature:g}_P{load:g}"
                if not (ld / "manifest.json").is_file():
                    render("bed_compression", {"bed": str(d), "temperature": args.temperature, "load": load}, ld)
                linfo = _run(ld, args.timeout, args.np)
                c = bed_case(ld)
                row[settle][f"final_{load:g}"] = c["final"] if c else None
                row[settle][f"steady_{load:g}"] = bool(c and c["steady"])
                row[settle][f"load_cpu_{load:g}"] = linfo["cpu"]
                print(f"  load {load:g} kPa: final {row[settle][f'final_{load:g}']} cpu {linfo['cpu']} s", flush=True)
        rows.append(row)
    (args.out / "bed_settle_compare.json").write_text(json.dumps(rows, indent=1) + "\n")

    head = (
        "| seed | bonded: CPU s | rigid: CPU s | CPU rigid/bonded | bonded: initial porosity "
        "| rigid: initial porosity "
        "| difference (rigid - bonded) | at rest (bonded, rigid) | intact bonds (bonded, rigid) |"
    )
    loads = [f"{x:g}" for x in args.load]
    for x in loads:
        k = f"{args.temperature:g} C {x} kPa final"
        head += f" {k}: bonded | {k}: rigid | {k}: rigid - bonded |"
    lines = [
        f"`{' '.join(['benchmarks/bed_settle_compare.py', *sys.argv[1:]])}` "
        f"({'one rank' if args.np == 1 else f'{args.np} ranks'} per run, one run at a time; "
        "CPU = the LIGGGHTS process's user + system time)",
        "",
        head,
        "|" + "---|" * (head.count("|") - 1),
    ]
    ratios, diffs, fdiffs = [], [], {x: [] for x in loads}
    for r in rows:
        b, g = r["bonded"], r["rigid"]
        ratio = g["cpu"] / b["cpu"] if b["cpu"] else None
        diff = (g["porosity"] - b["porosity"]) if b["porosity"] is not None and g["porosity"] is not None else None
        ratios.append(ratio)
        diffs.append(diff)
        cells = [
            str(r["seed"]),
            f"{b['cpu']:.1f}",
            f"{g['cpu']:.1f}",
            f"{ratio:.3f}" if ratio else "-",
            f"{b['porosity']:.4f}" if b["porosity"] is not None else "-",
            f"{g['porosity']:.4f}" if g["porosity"] is not None else "-",
            f"{diff:+.4f}" if diff is not None else "-",
            f"{b['at_rest']}, {g['at_rest']}",
            f"{b['intact']:g}, {g['intact']:g}" if b["intact"] is not None and g["intact"] is not None else "-",
        ]
        for x in loads:
            fb, fg = b.get(f"final_{x}"), g.get(f"final_{x}")
            fd = fg - fb if fb is not None and fg is not None else None
            fdiffs[x].append(fd)
            cells += [
                f"{fb:.4f}" if fb is not None else "-",
                f"{fg:.4f}" if fg is not None else "-",
                f"{fd:+.4f}" if fd is not None else "-",
            ]
        lines.append("| " + " | ".join(cells) + " |")
    if len(rows) > 1:
        cells = ["mean +- sd", "", "", mean_sd(ratios, ".4g", ".2g"), "", "", mean_sd(diffs, ".4g", ".2g"), "", ""]
        for x in loads:
            cells += ["", "", mean_sd(fdiffs[x], ".4g", ".2g")]
        lines.append("| " + " | ".join(cells) + " |")
    table = "\n".join(lines) + "\n"
    print(table)
    if args.md:
        args.md.parent.mkdir(parents=True, exist_ok=True)
        args.md.write_text(table)
    return 0


if __name__ == "__main__":
    sys.exit(main())
