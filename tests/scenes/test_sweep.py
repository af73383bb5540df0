"""Sweeps: one run directory per point, finished runs skipped, failures isolated, resume."""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from spdem.scenes import render
from spdem.scenes.runner import render_sweep, restart_file, run_dir, run_many, summary

# a tiny agglomerate (14 sub-particles) packs in a second or two
TINY = {"radius": 3.3e-3, "max_time": 0.02, "relax_time": 0.0005}


def test_sweep_runs_each_point_then_skips_them(liggghts, tmp_path):
    dirs = render_sweep("agglomerate", TINY, {"packing_fraction": [0.45, 0.5], "seed": [1, 2]}, tmp_path)
    assert sorted(d.name for d in dirs) == sorted(["packing_fraction0.45_seed1", "packing_fraction0.45_seed2",
                                                    "packing_fraction0.5_seed1", "packing_fraction0.5_seed2"])
    res = run_many(dirs, nprocs=1, jobs=2, progress=False)
    assert all(r.ok and not r.skipped for r in res), summary(res)
    for d in dirs:
        man = json.loads((d / "manifest.json").read_text())
        assert man["sweep_point"] and json.loads((d / "done.json").read_text())["rc"] == 0
        assert (d / "agglomerate.txt").is_file()
    ns = {d.name: json.loads((d / "manifest.json").read_text())["context"]["N"] for d in dirs}
    assert ns["packing_fraction0.45_seed1"] < ns["packing_fraction0.5_seed1"]
    again = run_many(render_sweep("agglomerate", TINY, {"packing_fraction": [0.45, 0.5], "seed": [1, 2]}, tmp_path),
                     progress=False)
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


def test_interrupted_run_resumes_from_its_restart_file(liggghts, tmp_path):
    values = {"n_agg": 6, "cyl_radius": 0.012, "cyl_height": 0.06, "check_time": 0.002, "max_time": 0.3,
              "restart_time": 0.002}
    d = render("bed_generation", values, tmp_path / "bed").parent
    first = run_dir(d, timeout=12)
    if first.ok:
        pytest.skip("the machine finished the small bed within the timeout; nothing to resume")
    assert first.rc == -9 and restart_file(d) is not None, "killed after at least one restart file"
    second = run_dir(d)
    assert second.ok and second.resumed, second.message
    out = (d / "run.out").read_text()
    assert "SETTLED" in out and (d / "bed.restart").is_file()
    done = json.loads((d / "done.json").read_text())
    assert done["resumed"] and "-var resume 1" in done["command"]
    log = (d / "log.liggghts").read_text()
    assert "read_restart    ${restart_file}" in log or "read_restart restart." in log


def test_cli_sweep_dry_run_makes_the_grid(tmp_path):
    r = subprocess.run([sys.executable, "-m", "spdem.scenes", "sweep", "agglomerate", "--out", str(tmp_path),
                        "--vary", "packing_fraction=0.4,0.5", "--vary", "radius=0.004,0.005", "--dry-run"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert len(list(tmp_path.glob("*/in.agglomerate"))) == 4


def test_bed_sweep_ramps_once_per_temperature_and_branches_every_load(liggghts, tmp_path):
    """A bed_compression sweep from a settled bed: one softening ramp (bed_ramp) per
    temperature, run first; every load of that temperature, load 0 included, starts from
    the ramp's end state without a ramp of its own, at the ramped bed's porosity."""
    from spdem.scenes.runner import render_stages
    from spdem.scenes.analysis import read_bed_load
    bed = render("bed_generation", {"n_agg": 6, "cyl_radius": 0.012, "cyl_height": 0.06, "check_time": 0.002,
                                    "max_time": 0.2, "restart_time": 0.0}, tmp_path / "bed").parent
    assert run_dir(bed).ok
    quick = {"ramp_time": 0.002, "steady_window": 0.008, "min_time": 0.004, "max_time": 0.02, "steady_tol": 0.01,
             "restart_time": 0.0, "dump_final": False}
    stages = render_stages("bed_compression", {"bed": str(bed), **quick}, {"temperature": [39.0], "load": [0.0, 2.0]},
                           tmp_path / "sweep")
    assert [[d.name for d in st] for st in stages] == [["ramp_temperature39"], ["temperature39_load0", "temperature39_load2"]]
    for st in stages:
        assert all(r.ok for r in run_many(st, progress=False))
    ramp = stages[0][0]
    softened = {ln.split()[i]: ln.split()[i + 1] for ln in (ramp / "run.out").read_text().splitlines()
                if ln.startswith("SOFTENED") for i in range(1, len(ln.split()) - 1, 2)}
    for d in stages[1]:
        man = json.loads((d / "manifest.json").read_text())
        assert man["context"]["nramp"] == 0 and "../ramp_temperature39/softened.restart" in (d / "in.bed_compression").read_text()
        t = read_bed_load(d)
        assert t["time_load"][0] == 0.0
        assert t["porosity"][0] == pytest.approx(float(softened["porosity"]), abs=0.003)
