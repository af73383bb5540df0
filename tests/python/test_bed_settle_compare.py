"""benchmarks/bed_settle_compare.py: a run interrupted in one call resumes in the next, and its
cost is the sum over the calls (a paper-scale bed takes several sessions)."""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import pytest

from spdem.checkout import ROOT
from spdem.running import runner

# from the checkout (SPDEM_ROOT), so that scripts/mutate.py's shadow checkout is the one tested
_SPEC = importlib.util.spec_from_file_location("bed_settle_compare", ROOT / "benchmarks" / "bed_settle_compare.py")
compare = importlib.util.module_from_spec(_SPEC)
_SPEC.loader.exec_module(compare)


def test_an_interrupted_run_is_costed_over_its_calls(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    cpu = {"s": 100.0}
    calls: list[dict] = []

    def fake_run_dir(d: Path, nprocs: int = 1, timeout: float | None = None, **kw) -> runner.RunResult:
        calls.append(dict(nprocs=nprocs, **kw))
        cpu["s"] += 5.0 if len(calls) == 1 else 7.0
        if len(calls) == 1:
            raise KeyboardInterrupt  # Ctrl-C in the first call
        (d / "done.json").write_text(json.dumps({"rc": 0}))
        return runner.RunResult(d, 0, 7.0, resumed=True, loop_time=6.5)

    monkeypatch.setattr(runner, "run_dir", fake_run_dir)
    monkeypatch.setattr(compare, "cpu_children", lambda: cpu["s"])
    with pytest.raises(KeyboardInterrupt):
        compare._run(tmp_path, 60.0, 2)
    first = json.loads((tmp_path / "cost.json").read_text())
    assert first["cpu"] == pytest.approx(5.0) and first["calls"] == 1 and not first["ok"]
    info = compare._run(tmp_path, 60.0, 2)
    assert info["ok"] and info["cpu"] == pytest.approx(12.0) and info["calls"] == 2 and info["nprocs"] == 2
    assert "resume" not in calls[1] or calls[1]["resume"], "the second call resumes the run"
    assert compare._run(tmp_path, 60.0, 2) == info and len(calls) == 2, "a finished run is not run again"


def test_sigterm_ends_the_call_and_still_costs_it(tmp_path: Path) -> None:
    """SIGTERM (a session's end, `kill PID`) to the script: its run is ended and its cost.json
    written, exit 143 (before: Python's default SIGTERM left no cost.json and the LIGGGHTS ranks
    running as orphans)."""
    import subprocess
    import sys

    snippet = f"""
import importlib.util, os, signal, sys, time
sys.argv = ["bed_settle_compare.py", "--out", {str(tmp_path / "out")!r}, "--md", {str(tmp_path / "t.md")!r}]
spec = importlib.util.spec_from_file_location("c", {str(ROOT / "benchmarks" / "bed_settle_compare.py")!r})
c = importlib.util.module_from_spec(spec); spec.loader.exec_module(c)
from spdem.running import runner
def fake_run_dir(d, **kw):
    os.kill(os.getpid(), signal.SIGTERM)
    time.sleep(30)
runner.run_dir = fake_run_dir
sys.exit(c.main())
"""
    p = subprocess.run([sys.executable, "-c", snippet], capture_output=True, text=True, timeout=300)
    assert p.returncode == 143, p.stderr[-2000:]
    costs = list((tmp_path / "out").rglob("cost.json"))
    assert len(costs) == 1, p.stderr[-2000:]
    info = json.loads(costs[0].read_text())
    assert info["calls"] == 1 and not info["ok"]
