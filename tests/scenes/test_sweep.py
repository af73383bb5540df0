"""Sweeps: one run directory per point, finished runs skipped, failures isolated, resume."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from spdem.running.runner import restart_file, run_dir, run_many, summary
from spdem.scenes import render
from spdem.studies.sweep import render_sweep
from tests.scenes.beds import TINY_BED
from tests.scenes.kill import kill_at_loop

# a tiny agglomerate (14 sub-particles) packs in a second or two
TINY = {"radius": 3.3e-3, "max_time": 0.02, "relax_time": 0.0005}


def test_sweep_runs_each_point_then_skips_them(liggghts, tmp_path):
    dirs = render_sweep("agglomerate", TINY, {"packing_fraction": [0.45, 0.5], "seed": [1, 2]}, tmp_path)
    assert sorted(d.name for d in dirs) == sorted(
        [
            "packing_fraction0.45_seed1",
            "packing_fraction0.45_seed2",
            "packing_fraction0.5_seed1",
            "packing_fraction0.5_seed2",
        ]
    )
    res = run_many(dirs, nprocs=1, jobs=2, progress=False)
    assert all(r.ok and not r.skipped for r in res), summary(res)
    for d in dirs:
        man = json.loads((d / "manifest.json").read_text())
        assert man["sweep_point"] and json.loads((d / "done.json").read_text())["rc"] == 0
        assert (d / "agglomerate.txt").is_file()
    ns = {d.name: json.loads((d / "manifest.json").read_text())["context"]["N"] for d in dirs}
    assert ns["packing_fraction0.45_seed1"] < ns["packing_fraction0.5_seed1"]
    again = run_many(
        render_sweep("agglomerate", TINY, {"packing_fraction": [0.45, 0.5], "seed": [1, 2]}, tmp_path), progress=False
    )
    assert all(r.skipped for r in again)


def test_a_failed_run_is_reported_and_the_others_finish(liggghts, tmp_path):
    good = render("agglomerate", TINY, tmp_path / "good").parent
    bad = render("agglomerate", TINY, tmp_path / "bad").parent
    deck = bad / "in.agglomerate"
    deck.write_text(deck.read_text().replace("run             1\n", "run             1\nnot_a_command 1\n", 1))
    res = run_many([bad, good], nprocs=1, jobs=2, progress=False)
    by = {r.rundir.name: r for r in res}
    assert by["good"].ok and not by["bad"].ok
    assert "not_a_command" in by["bad"].message or "Unknown command" in by["bad"].message
    assert (bad / "failed.json").is_file() and not (bad / "done.json").is_file()
    assert "1 failed" in summary(res)


BED6 = {**TINY_BED, "max_time": 0.3, "restart_time": 0.002}
# the resumed run starts from the last restart file, at a step where the uninterrupted run had
# its neighbour lists built at other steps: the paths part at round-off and the bed settles a
# little differently (measured: 0.5195 resumed against 0.5190, at rest one check later, same
# bonds), as between 1 and 2 ranks: the tolerance is ten times that
RESUME_POROSITY_TOL = 0.005


@pytest.mark.slow
def test_killed_sweep_point_resumes_to_the_same_state(liggghts, tmp_path):
    ref = render("bed_generation", BED6, tmp_path / "ref").parent
    assert run_dir(ref).ok
    point = render_sweep("bed_generation", BED6, {"seed": [1]}, tmp_path / "sweep")
    kill_at_loop(point[0] / "in.bed_generation")
    first = run_many(point, progress=False)[0]
    assert first.rc == -9 and not first.ok, first.message  # killed, deterministically
    assert restart_file(point[0]) is not None and (point[0] / "failed.json").is_file()
    again = render_sweep("bed_generation", BED6, {"seed": [1]}, tmp_path / "sweep")
    assert again == point and "kill_liggghts" in (point[0] / "in.bed_generation").read_text(), (
        "the interrupted point is kept as it is, to resume"
    )
    second = run_many(again, progress=False)[0]
    assert second.ok and second.resumed, second.message
    done = json.loads((point[0] / "done.json").read_text())
    assert done["resumed"] and "-var resume 1" in done["command"]
    log = (point[0] / "log.liggghts").read_text()
    assert "read_restart" in log
    words = lambda d: dict(
        zip(
            *[iter(next(ln for ln in (d / "run.out").read_text().splitlines() if ln.startswith("BED ")).split()[1:])]
            * 2
        )
    )
    a, b = words(ref), words(point[0])
    assert "SETTLED at rest" in (point[0] / "run.out").read_text()
    assert b["atoms"] == a["atoms"] and b["intact"] == a["intact"]
    assert float(b["porosity"]) == pytest.approx(float(a["porosity"]), abs=RESUME_POROSITY_TOL)


def test_cli_sweep_dry_run_makes_the_grid(tmp_path):
    r = subprocess.run(
        [
            sys.executable,
            "-m",
            "spdem.scenes",
            "sweep",
            "agglomerate",
            "--out",
            str(tmp_path),
            "--vary",
            "packing_fraction=0.4,0.5",
            "--vary",
            "radius=0.004,0.005",
            "--dry-run",
        ],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 0, r.stderr
    assert len(list(tmp_path.glob("*/in.agglomerate"))) == 4


@pytest.mark.slow
def test_bed_sweep_ramps_once_per_temperature_and_branches_every_load(small_bed, tmp_path):
    """A bed_compression sweep from a settled bed: one softening ramp (bed_ramp) per
    temperature, run first; every load of that temperature, load 0 included, starts from
    the ramp's end state without a ramp of its own, at the ramped bed's porosity."""
    from spdem.measurements.run_numbers import read_bed_load
    from spdem.studies.sweep import render_stages

    bed = small_bed
    quick = {
        "ramp_time": 0.002,
        "steady_window": 0.008,
        "min_time": 0.004,
        "max_time": 0.02,
        "steady_tol": 0.01,
        "restart_time": 0.0,
        "dump_final": False,
    }
    stages = render_stages(
        "bed_compression", {"bed": str(bed), **quick}, {"temperature": [39.0], "load": [0.0, 2.0]}, tmp_path / "sweep"
    )
    assert [[d.name for d in st] for st in stages] == [
        ["ramp_temperature39"],
        ["temperature39_load0", "temperature39_load2"],
    ]
    for st in stages:
        assert all(r.ok for r in run_many(st, progress=False))
    ramp = stages[0][0]
    softened = {
        ln.split()[i]: ln.split()[i + 1]
        for ln in (ramp / "run.out").read_text().splitlines()
        if ln.startswith("SOFTENED")
        for i in range(1, len(ln.split()) - 1, 2)
    }
    for d in stages[1]:
        man = json.loads((d / "manifest.json").read_text())
        assert (
            man["context"]["nramp"] == 0
            and "../ramp_temperature39/softened.restart" in (d / "in.bed_compression").read_text()
        )
        t = read_bed_load(d)
        assert t["time_load"][0] == 0.0
        assert t["porosity"][0] == pytest.approx(float(softened["porosity"]), abs=0.003)
