"""An interrupted `python -m spdem.scenes run` must not leave MPI ranks running.

The runner starts mpirun in its own process group and ends that group when it is itself
ended (SIGTERM) or times out; this test sends SIGTERM in the middle of a 2-rank run and
then looks for any process still working in the run directory.
"""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from spdem.scenes import render


def processes_in(directory: Path) -> list[int]:
    """PIDs of the processes whose working directory is `directory` (Linux /proc)."""
    found = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            if Path(os.readlink(entry / "cwd")).resolve() == directory.resolve():
                found.append(int(entry.name))
        except OSError:
            continue
    return found


@pytest.mark.slow
@pytest.mark.mpi
@pytest.mark.skipif(not Path("/proc/self/cwd").exists(), reason="needs /proc")
def test_sigterm_ends_the_mpi_ranks(liggghts, tmp_path):
    d = tmp_path / "tensile"
    render("tensile", {"strain_max": 0.5}, d)          # long enough not to finish by itself
    runner = subprocess.Popen([sys.executable, "-m", "spdem.scenes", "run", str(d), "--np", "2"],
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    deadline = time.time() + 120
    while time.time() < deadline:
        if (d / "run.out").is_file() and "Step" in (d / "run.out").read_text(errors="replace"):
            break
        assert runner.poll() is None, runner.stdout.read().decode(errors="replace")
        time.sleep(0.5)
    else:
        pytest.fail("the run did not start within 120 s")
    assert len(processes_in(d)) >= 2, "two ranks are running"
    runner.send_signal(signal.SIGTERM)
    rc = runner.wait(timeout=60)
    assert rc == 128 + signal.SIGTERM
    time.sleep(1.0)
    left = processes_in(d)
    assert not left, f"processes left running in {d}: {left}"
    assert not (d / "done.json").exists()


@pytest.mark.slow
@pytest.mark.skipif(not Path("/proc/self/cwd").exists(), reason="needs /proc")
def test_sigterm_to_a_sweep_marks_nothing_done_and_starts_nothing_more(liggghts, tmp_path):
    """A 1-rank LIGGGHTS ended by SIGTERM writes a forced restart file and exits with 0: the
    runner must still not mark it done (a resume would skip it, its results missing), and the
    sweep's queued runs must not start once it is stopped (both happened: session 7)."""
    out = tmp_path / "sweep"
    runner = subprocess.Popen([sys.executable, "-m", "spdem.scenes", "sweep", "tensile", "--out", str(out),
                               "--set", "strain_max=0.5", "--vary", "seed=1,2,3", "--jobs", "2"],
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    deadline = time.time() + 180
    started: list[Path] = []
    while time.time() < deadline:
        started = [p.parent for p in out.glob("*/run.out") if "Step" in p.read_text(errors="replace")]
        if len(started) >= 2:
            break
        assert runner.poll() is None, runner.stdout.read().decode(errors="replace")
        time.sleep(0.5)
    else:
        pytest.fail("two runs did not start within 180 s")
    runner.send_signal(signal.SIGTERM)
    rc = runner.wait(timeout=60)
    assert rc == 128 + signal.SIGTERM
    time.sleep(1.0)
    runs = sorted(p for p in out.iterdir() if (p / "manifest.json").is_file())
    assert len(runs) == 3
    assert not [p for p in runs if (p / "done.json").exists()], "an interrupted run was marked done"
    assert not [p for p in runs if p not in started and (p / "run.out").exists()], "a queued run started after SIGTERM"
    assert not [p for p in runs if processes_in(p)], "processes left running"
