"""bed_generation settle=rigid: the agglomerates settled as rigid bodies, then bonded in place
(issue 29 item 1), against the bonded settling of the same placed bed (the session's small_bed).
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from spdem.readers.dump import read_dump
from spdem.running.runner import run_dir
from spdem.scenes import render
from spdem.scenes.errors import SceneError
from tests.lmp import read_table
from tests.scenes.beds import LOADED_39C, SMALL_BED
from tests.scenes.kill import kill_at_loop

# The small bed (10 agglomerates in a cylinder 2.5 agglomerate diameters wide) settled both ways
# from the same placement: its porosity is set by where a few agglomerates come to rest, one
# agglomerate's volume being 1/10 of the solid (a whole agglomerate higher or lower moves the
# porosity by about 0.03). The tolerance is a third of that: the rigid bodies may rest in another
# pose than the deformable ones, but not a layer higher or lower.
POROSITY_TOL = 0.01
# a resumed run: fix rigid takes each body's motion back from its sub-particles' velocities in the
# restart file, and the neighbour lists are built at other steps: the paths part at round-off
RESUME_POROSITY_TOL = 0.005


def _words(out: str, key: str) -> dict[str, float]:
    line = [ln for ln in out.splitlines() if ln.startswith(key + " ")][-1].split()[1:]
    return {line[i]: float(line[i + 1]) for i in range(0, len(line) - 1, 2)}


def test_rigid_needs_the_deposit_placement(tmp_path):
    with pytest.raises(SceneError, match="placement=deposit"):
        render("bed_generation", {**SMALL_BED, "settle": "rigid", "placement": "insert"}, tmp_path)


@pytest.fixture(scope="module")
def rigid_bed(liggghts, tmp_path_factory) -> Path:
    d = tmp_path_factory.mktemp("rigid_bed")
    render("bed_generation", {**SMALL_BED, "settle": "rigid"}, d)
    r = run_dir(d, nprocs=1, timeout=1800)
    assert r.ok, r.message
    return d


@pytest.mark.slow
def test_rigid_settled_bed_is_bonded_in_place_and_at_rest(rigid_bed, small_bed):
    out = (rigid_bed / "run.out").read_text()
    ref = (small_bed / "run.out").read_text()
    assert "RIGID_SETTLED at rest" in out, "the rigid bodies came to rest"
    assert re.search(r"^SETTLED at rest", out, re.M), "the bonded bed is at rest after its relaxation"
    b, rb = _words(out, "BED"), _words(ref, "BED")
    assert b["ke_ratio"] < 1e-3
    # the bonds: formed in place when the rigid bed was at rest, as many as the bonded path forms
    # from the same placed copies (each agglomerate is a rigid copy of the template), none broken
    formed = _words(out, "BONDED_IN_PLACE")["bonds"]
    inserted = re.search(r"^INSERTED atoms \d+ agglomerates \d+ \(wanted \d+\) bonds (\d+)", ref, re.M)
    formed_ref = float(inserted.group(1))
    assert formed == formed_ref > 0
    assert b["intact"] == formed_ref and b["broken"] == 0
    # every agglomerate keeps its sub-particles and its bonds (each sub-particle's intact count
    # summed over its agglomerate: twice the agglomerate's bonds, the same for every copy)
    f = read_dump(rigid_bed / "bed.dump")[-1]
    ids, counts = np.unique(f["f_agglomerateID"], return_counts=True)
    assert len(ids) == SMALL_BED["n_agg"] and np.all(counts == counts[0])
    per_agg = np.array([f["f_intactBonds"][f["f_agglomerateID"] == i].sum() / 2 for i in ids])
    assert np.all(per_agg == formed_ref / SMALL_BED["n_agg"]), per_agg
    # the porosity: within POROSITY_TOL of the bonded settling's
    assert b["porosity"] == pytest.approx(rb["porosity"], abs=POROSITY_TOL), (b, rb)
    t = read_table(rigid_bed / "bed.txt")
    assert t["height"][-1] < t["height"][0], "the bed fell and settled"
    assert np.all(np.diff(t["step"]) > 0), "one table, phase 2 appended to phase 1"


@pytest.mark.slow
def test_a_load_runs_from_the_rigid_settled_bed(rigid_bed, tmp_path):
    values = {"bed": str(rigid_bed), **LOADED_39C}
    render("bed_compression", values, tmp_path)
    r = run_dir(tmp_path, nprocs=1, timeout=1200, force=True)
    out = (tmp_path / "run.out").read_text()
    assert r.ok, "\n".join(out.splitlines()[-20:])
    t = read_table(tmp_path / "bed_compression.txt")
    assert t["height"][-1] < t["height"][0] - 1e-3, "the loaded plate moved down"
    assert t["porosity"][-1] < t["porosity"][0]


@pytest.mark.slow
@pytest.mark.parametrize(
    ("loop", "phase"),
    [("rigid_drag_loop", 1), ("settle_loop", 3)],
    ids=["killed-while-rigid", "killed-once-bonded"],
)
def test_a_killed_rigid_settling_resumes_in_its_phase(rigid_bed, tmp_path, loop, phase):
    """Killed (SIGKILL) in phase 1, as rigid bodies under the settling drag, or in phase 2, the
    bonded bed's final rest check: the resumed run goes on from that phase's own restart file
    (phase 1: rigid bodies read back from restart.a/b; phase 2: the bonded bed, phase 1 not run
    again) and ends with the bed of the run made at one go (the same bonds, the porosity within
    RESUME_POROSITY_TOL)."""
    render("bed_generation", {**SMALL_BED, "settle": "rigid"}, tmp_path)
    kill_at_loop(tmp_path / "in.bed_generation", loop)
    first = run_dir(tmp_path, nprocs=1, timeout=1800)
    assert first.rc == -9, first.message  # killed, deterministically
    assert f"rigid_phase equal {phase}" in (tmp_path / "rigid_phase.in").read_text()
    killed = read_table(tmp_path / "bed.txt")
    second = run_dir(tmp_path, nprocs=1, timeout=1800)
    assert second.ok and second.resumed, second.message
    out, ref = (tmp_path / "run.out").read_text(), (rigid_bed / "run.out").read_text()
    if phase == 3:
        assert "RIGID_BODIES" not in out and "BONDED_IN_PLACE" not in out, "phase 1 was run again"
    else:
        assert "RIGID_SETTLED at rest" in out
        assert _words(out, "BONDED_IN_PLACE")["bonds"] == _words(ref, "BONDED_IN_PLACE")["bonds"]
    assert re.search(r"^SETTLED at rest", out, re.M)
    t = read_table(tmp_path / "bed.txt")  # raw rows: the killed run's, then the resumed run's
    n = len(killed["step"])
    # the resumed rows go on from the newer restart file, written at most restart_time before the
    # kill, itself at most one check after the killed run's last row; the resumed run's first row
    # is at most one check after its restart file (a rerun from the placement would start again
    # near time 0)
    t_kill, t_again, dt_row = killed["time"][-1], t["time"][n], SMALL_BED["check_time"]
    assert t_kill - SMALL_BED["restart_time"] < t_again <= t_kill + 2 * dt_row, (
        t_kill,
        t_again,
    )
    b, rb = _words(out, "BED"), _words(ref, "BED")
    assert b["intact"] == rb["intact"] and b["broken"] == rb["broken"] == 0
    assert b["porosity"] == pytest.approx(rb["porosity"], abs=RESUME_POROSITY_TOL), (b, rb)


@pytest.mark.slow
def test_a_killed_brief_relaxation_keeps_its_time_limit(tmp_path):
    """rigid_relax=brief, killed in its final rest check: the resumed run keeps the check's start
    (t_final in bed_phase.in) and so its end, at most final_time after it (before: each resume wrote
    t_final again, so the check's limit moved on with every interruption)."""
    values = {**SMALL_BED, "settle": "rigid", "rigid_relax": "brief", "final_time": 0.02}
    render("bed_generation", values, tmp_path)
    # killed 0.012 s into the check: a periodic restart file (every 0.01 s) lies after its start
    kill_at_loop(tmp_path / "in.bed_generation", "settle_loop", when="$(v_t) > $(v_t_final+0.012)")
    first = run_dir(tmp_path, nprocs=1, timeout=1800)
    assert first.rc == -9, first.message
    phase = (tmp_path / "bed_phase.in").read_text()
    assert "phase equal 2" in phase
    second = run_dir(tmp_path, nprocs=1, timeout=1800)
    assert second.ok and second.resumed, second.message
    assert (tmp_path / "bed_phase.in").read_text() == phase, "t_final kept"
    t_final = float(re.search(r"t_final equal (\S+)", phase).group(1))
    out = (tmp_path / "run.out").read_text()
    assert _words(out, "REST_REFERENCE")["time"] > t_final, "resumed from a restart inside the check"
    # the limit is tested before each check's chunk: the last may end one check past it
    assert _words(out, "BED")["time"] <= t_final + values["final_time"] + SMALL_BED["check_time"] + 1e-9
