"""The demo: the reduced-scale reproduction of the paper end to end
(``python -m spdem.scenes demo``, called by scripts/demo.sh).

Specimens (tensile and compression with each column's parameter set) and the bed of 136
agglomerates -> bed compression at 35 C for the paper's loads, each branching from one
softening ramp (and 37, 39 C if the time budget allows) -> numbers, plots, pictures and the
report (spdem.outputs.report_folder) into one results folder.
"""

from __future__ import annotations

import json
import sys
import time
import traceback
from pathlib import Path

from spdem.checkout import SETS_DIR
from spdem.outputs.report_folder import report_runs
from spdem.outputs.summary import summary_markdown
from spdem.running.runner import StageStart, run_many, summary
from spdem.running.stages import run_stages
from spdem.scenes.render import render
from spdem.scenes.sets import set_path
from spdem.studies.specimens import SPECIMEN_SETTINGS
from spdem.studies.sweep import render_stages

CREEP_SET = "reduced5_visco"  # the demo's third specimen column: the reduced set with its bonds' creep fitted
# the paper-scale column: the paper's own model (Table 1, nothing fitted), so that its numbers are
# predictions (paper_fitted, the open choices fitted at 10 per radius: --paper-set paper_fitted)
PAPER_SET = "table1"


def _log(msg: str) -> None:
    print(f"[demo {time.strftime('%H:%M:%S')}] {msg}", file=sys.stderr, flush=True)


def demo(
    out: Path,
    work: Path,
    loads: list[float],
    temperatures: list[float],
    extra_temperatures: list[float],
    extra_loads: list[float],
    nprocs: int = 2,
    jobs: int = 2,
    budget: float = 1200.0,
    bed_values: dict | None = None,
    load_values: dict | None = None,
    reduced_set: str = "reduced5",
    paper_set: str | None = None,
    creep_set: str | None = None,
) -> int:
    """The reduced-scale reproduction end to end; returns 0 if every run succeeded.

    1. specimens and the bed, all at once (``jobs`` at a time): tensile and compression with the
       calibrated reduced set and with the paper-scale set (default table1: predicted), the bed of 136
       agglomerates with the reduced set; and the specimens with ``creep_set`` (the reduced
       resolution with its bonds' creep fitted too: default reduced5_visco where it is shipped,
       "" none), a column of its own (the bed keeps the reduced set: the paper's model);
    2. one softening ramp per temperature, then every load branching from it;
    3. more temperatures if the time budget allows; 4. numbers, plots, pictures, summary."""
    t0 = time.time()
    out, work = Path(out), Path(work)
    out.mkdir(parents=True, exist_ok=True)
    work.mkdir(parents=True, exist_ok=True)
    if paper_set is None:
        paper_set = PAPER_SET
    if creep_set is None:
        creep_set = CREEP_SET if _set_exists(CREEP_SET) else ""
    for name in (reduced_set, paper_set, *([creep_set] if creep_set else [])):
        set_path(name)  # a clear error now rather than after the first runs
    timing: dict[str, float] = {}
    failures: list[str] = []

    def stage(name: str, t: float) -> None:
        timing[name] = round(time.time() - t, 1)
        _log(f"{name}: {timing[name]} s (total {time.time() - t0:.0f} s)")

    # 1. specimens (both scales) and the bed, in one pool
    t = time.time()
    dirs = []
    # the tensile curve sampled as the calibration samples it (the end of linearity moves with the
    # sampling: 1.75e5 Pa every 0.05 % strain, 1.82e5 every 0.1 %, the same run of reduced5)
    sampling = {"output_strain": SPECIMEN_SETTINGS["tensile"]["output_strain"]}
    columns = [("reduced", reduced_set), *([("reduced_creep", creep_set)] if creep_set else []), ("paper", paper_set)]
    for scale, sname in columns:
        for scene, extra in (("tensile", {"strain_max": 0.1, **sampling}), ("compression", {})):
            d = work / scale / scene
            if not (d / "done.json").is_file():
                render(scene, {"set": sname, **extra}, d)
            dirs.append(d)
    bed = work / "bed_generation"
    if not (bed / "done.json").is_file():
        render("bed_generation", {"set": reduced_set, **(bed_values or {})}, bed)
    # the paper-scale tensile test and the bed are the long ones: they start first
    order = [work / "paper" / "tensile", bed] + [d for d in dirs if d.name != "tensile" or d.parent.name != "paper"]
    res = run_many(order, nprocs=1, jobs=jobs, desc="specimens and bed")
    failures += [str(r.rundir) for r in res if not r.ok]
    stage("specimens+bed", t)

    if (bed / "done.json").is_file():
        # 2. bed compression: a ramp per temperature, then the loads
        t = time.time()
        base = {"bed": str(bed), **(load_values or {})}
        sweep_dir = work / "bed_compression"
        res = _bed_stages(
            render_stages("bed_compression", base, {"temperature": temperatures, "load": loads}, sweep_dir),
            "bed compression",
        )
        failures += [str(x.rundir) for x in res if not x.ok]
        stage("bed_compression", t)
        # 3. more temperatures if they fit: core-seconds of one load run, then n at once
        if extra_temperatures:
            loads_done = [
                x
                for x in res
                if not x.skipped and x.rundir.parent == sweep_dir and not x.rundir.name.startswith("ramp")
            ]
            per_run = max((x.wall for x in loads_done), default=0.0) * min(1.0, jobs / max(1, len(loads_done)))
            n = len(extra_temperatures) * len(extra_loads)
            need = per_run * max(1.0, n / max(1, jobs)) + 30.0
            left = budget - (time.time() - t0) - 90.0
            if need <= left:
                t = time.time()
                res = _bed_stages(
                    render_stages(
                        "bed_compression", base, {"temperature": extra_temperatures, "load": extra_loads}, sweep_dir
                    ),
                    "bed compression (more T)",
                )
                failures += [str(x.rundir) for x in res if not x.ok]
                stage("bed_compression_more_T", t)
            else:
                _log(f"skipping {extra_temperatures} C: about {need:.0f} s needed, {left:.0f} s left in the budget")
                timing["bed_compression_more_T_skipped_need_s"] = round(need, 1)
    else:
        failures.append(str(bed))

    # 4. post-processing
    t = time.time()
    (out / "timing.json").write_text(
        json.dumps(dict(timing=timing, failures=failures, nprocs=nprocs, jobs=jobs), indent=1) + "\n"
    )
    try:
        report_runs(work, out)
    except Exception as exc:  # noqa: BLE001 - report, keep the runs
        _log(f"post-processing failed: {type(exc).__name__}: {exc}")
        failures.append("postprocess")
        traceback.print_exc()
    stage("postprocess", t)
    timing["total"] = round(time.time() - t0, 1)
    (out / "timing.json").write_text(
        json.dumps(dict(timing=timing, failures=failures, nprocs=nprocs, jobs=jobs), indent=1) + "\n"
    )
    if (out / "summary.json").is_file():
        (out / "summary.md").write_text(
            summary_markdown(json.loads((out / "summary.json").read_text()), out / "timing.json")
        )
    _log(f"done in {timing['total']} s; failures: {failures or 'none'}")
    return 0 if not failures else 1


def _set_exists(name: str) -> bool:
    return (SETS_DIR / f"{name}.toml").is_file()


def _bed_stages(stages: list[list[Path]], desc: str) -> list:
    """The bed's stages one after the other, all the runs of a stage at once (single rank: with
    more runs than cores they share the cores evenly), each stage's summary in the log."""

    def logged(s: StageStart, nstages: int) -> None:
        _log(f"{desc} stage {s.stage}:\n" + summary(s.results))

    return run_stages(stages, nprocs=1, jobs=None, desc=desc, on_stage=logged).results or []
