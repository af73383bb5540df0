"""Run rendered run directories with LIGGGHTS: one at a time or a sweep of many.

A run directory (see ``render.py``) is run from inside itself::

    [mpirun -np N --oversubscribe [--allow-run-as-root]] build/bin/liggghts -in in.<scene> -log log.liggghts

State files written here:

- ``done.json``: the run finished (exit code 0); a sweep skips such runs.
- ``failed.json``: the last attempt failed (exit code, tail of the output); retried next time.
- ``run.out``: screen output of the last attempt; ``log.liggghts`` the LIGGGHTS log. A
  resumed attempt logs to ``log.resume<k>.liggghts`` and is then appended to ``log.liggghts``.

Resume: decks that write periodic restart files (``restart N restart.a restart.b``) accept
``-var resume 1 -var restart_file F``; an interrupted run is restarted from the newer
readable one of the two. Decks without restart files are run again from the start.
"""

from __future__ import annotations

import contextlib
import json
import os
import re
import signal
import subprocess
import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor, as_completed
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterable

from tqdm import tqdm

from spdem.checkout import LIGGGHTS
from spdem.running.progress import RunProgress
from spdem.scenes.errors import SceneError


def mpi_prefix(nprocs: int, launcher: str = "mpirun", srun_mpi: str = "pmix") -> list[str]:
    """The command that starts ``nprocs`` ranks: ``mpirun`` on this machine, ``srun`` inside a
    Slurm allocation (executors.py's Slurm tasks; ``srun_mpi`` is its --mpi plugin)."""
    if nprocs <= 1:
        return []
    if launcher == "srun":
        return ["srun", f"--mpi={srun_mpi}", "--ntasks", str(nprocs), "--kill-on-bad-exit=1"]
    if launcher != "mpirun":
        raise SceneError("launcher", f"unknown launcher {launcher!r} (known: mpirun, srun)")
    extra = ["--allow-run-as-root"] if hasattr(os, "geteuid") and os.geteuid() == 0 else []
    return ["mpirun", "-np", str(nprocs), "--oversubscribe", *extra]


# ----------------------------------------------------------------------------- child processes
# Every LIGGGHTS (or mpirun) child runs in its own process group and is registered here, so
# that a timeout, Ctrl-C or a SIGTERM to Python ends the whole group (mpirun and its ranks)
# instead of leaving orphaned ranks running; restart files written so far stay for a resume.
_CHILDREN: set[subprocess.Popen] = set()
_CHILDREN_LOCK = threading.Lock()
# set once the runner is being stopped: a LIGGGHTS ended by SIGTERM may still exit with 0 (a
# 1-rank run writes its forced restart file and exits cleanly), so no run that ends after this
# is marked done, and no new run starts
_STOPPING = threading.Event()
# the run directories whose LIGGGHTS is running now: named, with how to resume them, when the
# runner is stopped
_RUNNING: set[Path] = set()
_INTERRUPTED: set[Path] = set()  # those of them that were running when the runner was stopped


def _end_group(proc: subprocess.Popen, grace: float = 10.0) -> None:
    if proc.poll() is not None:
        return
    for sig, wait in ((signal.SIGTERM, grace), (signal.SIGKILL, 5.0)):
        try:
            os.killpg(proc.pid, sig)
        except ProcessLookupError:
            return
        try:
            proc.wait(timeout=wait)
            return
        except subprocess.TimeoutExpired:
            continue


def stopping() -> bool:
    """Whether a signal (or an interrupt) is ending this process's runs: a run that fails now
    was stopped, not refused by its physics."""
    return _STOPPING.is_set()


def end_children() -> None:
    """End every running child started by `run_process` (its whole process group)."""
    _STOPPING.set()
    _INTERRUPTED.update(_RUNNING)
    with _CHILDREN_LOCK:
        procs = list(_CHILDREN)
    for proc in procs:
        _end_group(proc)


def resume_hint(how: str, dirs: Iterable[Path] | None = None) -> str:
    """What an interrupted command prints: what stopped it, the runs it ended and how to go on
    (their restart files, where the deck writes them, let ``run`` resume them)."""
    dirs = sorted(_RUNNING | _INTERRUPTED if dirs is None else dirs)
    if not dirs:
        return f"spdem.scenes: stopped by {how}; no run was in progress"
    names = " ".join(str(d) for d in dirs)
    return (
        f"spdem.scenes: stopped by {how}; ended {len(dirs)} run(s) in progress, none marked done. Resume with: "
        f"python -m spdem.scenes run {names} (a sweep, calibration or demo: the same command again; finished "
        f"runs are skipped, interrupted ones resume from restart.a/b where their deck writes them, else start again)"
    )


def _on_signal(signum: int, _frame: object) -> None:
    """SIGTERM/SIGHUP: end the children, say how to resume, exit with 128 + signal."""
    end_children()
    print(resume_hint(f"{signal.Signals(signum).name} (exit {128 + signum})"), file=sys.stderr, flush=True)
    raise SystemExit(128 + signum)


def install_signal_handlers() -> None:
    """On SIGTERM/SIGHUP end the children, print how to resume, then exit with 128 + signal
    (call from a CLI main)."""
    for sig in (signal.SIGTERM, signal.SIGHUP):
        signal.signal(sig, _on_signal)


def run_process(cmd: list[str], cwd: Path, stdout: Any, timeout: float | None = None, env: dict | None = None) -> int:
    """Run `cmd` in its own process group; return its exit code. On timeout the group is
    ended and subprocess.TimeoutExpired raised; on any other interruption (KeyboardInterrupt,
    SystemExit) the group is ended and the exception passes on."""
    proc = subprocess.Popen(cmd, cwd=cwd, stdout=stdout, stderr=subprocess.STDOUT, env=env, start_new_session=True)
    with _CHILDREN_LOCK:
        _CHILDREN.add(proc)
    try:
        return proc.wait(timeout=timeout)
    except BaseException:
        _end_group(proc)
        raise
    finally:
        with _CHILDREN_LOCK:
            _CHILDREN.discard(proc)


def manifest(rundir: Path) -> dict:
    p = Path(rundir) / "manifest.json"
    if not p.is_file():
        raise SceneError("rundir", f"{p} does not exist: render the scene into {rundir} first")
    return json.loads(p.read_text())


def is_done(rundir: Path) -> bool:
    p = Path(rundir) / "done.json"
    if not p.is_file():
        return False
    try:
        return json.loads(p.read_text()).get("rc") == 0
    except (OSError, ValueError):
        return False


def restart_file(rundir: Path) -> Path | None:
    """The newer non-empty one of restart.a / restart.b, or None."""
    files = [
        p for p in (Path(rundir) / "restart.a", Path(rundir) / "restart.b") if p.is_file() and p.stat().st_size > 0
    ]
    if not files:
        return None
    return max(files, key=lambda p: p.stat().st_mtime)


def deck_supports_resume(deck: Path) -> bool:
    return "variable        resume index 0" in deck.read_text()


# LIGGGHTS' own error line (error.cpp: "ERROR: ..." on rank 0, "ERROR on proc N: ..." on others)
LIGGGHTS_ERROR = re.compile(r"^ERROR(?: on proc \d+)?:.*$", re.M)


def failure_message(*texts: str) -> str:
    """Why a run failed, from its screen output and its log (in that order): LIGGGHTS' first
    own ``ERROR`` line; else the last other line naming an error that is not the MPI library's
    (Open MPI prints ``ORTE_ERROR_LOG``, ``PMIX_ERROR`` when a rank ends abruptly); else the
    output's last five lines."""
    for text in texts:
        m = LIGGGHTS_ERROR.search(text)
        if m:
            return m.group(0).strip()
    noise = ("ORTE_ERROR_LOG", "PMIX_ERROR", "OPAL_ERROR", "MPI_ERR", "[ERROR]")
    for text in texts:
        other = [ln for ln in text.splitlines() if "ERROR" in ln and not any(n in ln for n in noise)]
        if other:
            return other[-1].strip()
    return "\n".join(next((t for t in texts if t.strip()), "").splitlines()[-5:])


def loop_time(text: str) -> float:
    """Sum of the 'Loop time of X on N procs' of a LIGGGHTS output."""
    return sum(float(m.group(1)) for m in re.finditer(r"Loop time of ([0-9.eE+-]+) on", text))


@dataclass
class RunResult:
    rundir: Path
    rc: int
    wall: float
    skipped: bool = False
    resumed: bool = False
    message: str = ""
    loop_time: float = 0.0
    extra: dict = field(default_factory=dict)

    @property
    def ok(self) -> bool:
        return self.rc == 0


@dataclass
class StageStart:
    """One stage handed to an executor (spdem.running.stages): the results of the runs it has
    finished (local), or its submission (Slurm: a job array) and the job ids the next stage waits
    for."""

    stage: int
    dirs: list[Path]
    results: list[RunResult] = field(default_factory=list)
    submission: dict | None = None
    waits: list[str] = field(default_factory=list)

    @property
    def failed(self) -> bool:
        return any(not r.ok for r in self.results)


def run_dir(
    rundir: str | Path,
    nprocs: int = 1,
    timeout: float | None = None,
    force: bool = False,
    resume: bool = True,
    binary: Path = LIGGGHTS,
    launcher: str = "mpirun",
    srun_mpi: str = "pmix",
    progress: bool = False,
) -> RunResult:
    """Run (or resume) one rendered run directory; never raises for a failing run. ``progress``:
    show its simulated time (or strain) against its limit on stderr while it runs (progress.py:
    one line updated in place on a terminal, else a line every 30 s)."""
    rundir = Path(rundir)
    man = manifest(rundir)
    deck = rundir / man["deck"]
    if not deck.is_file():
        raise SceneError("rundir", f"{deck} does not exist")
    if not force and is_done(rundir):
        return RunResult(rundir, 0, 0.0, skipped=True, message="finished before: skipped")
    if not Path(binary).is_file():
        raise SceneError("liggghts", f"{binary} does not exist: build it with 'make liggghts'")
    if _STOPPING.is_set():
        return RunResult(rundir, -15, 0.0, message="not started: the runner is being stopped")
    (rundir / "done.json").unlink(missing_ok=True)
    if force:  # run again from the start: old restart files must not be resumed
        for f in ("restart.a", "restart.b"):
            (rundir / f).unlink(missing_ok=True)
    cmd = [*mpi_prefix(nprocs, launcher, srun_mpi), str(binary), "-in", deck.name]
    rs = restart_file(rundir) if (resume and deck_supports_resume(deck)) else None
    resumed = rs is not None and (rundir / "log.liggghts").is_file()
    if resumed:
        k = 1 + len(list(rundir.glob("log.resume*.liggghts")))
        log = f"log.resume{k}.liggghts"
        cmd += ["-var", "resume", "1", "-var", "restart_file", rs.name, "-log", log]
    else:
        log = "log.liggghts"
        cmd += ["-log", log]
    env = dict(os.environ, OMPI_MCA_rmaps_base_oversubscribe="1")
    t0 = time.time()
    _RUNNING.add(rundir)
    try:
        with (
            open(rundir / "run.out", "w") as out,
            RunProgress(rundir, man, log) if progress else contextlib.nullcontext(),
        ):
            rc = run_process(cmd, rundir, out, timeout=timeout, env=env)
        msg = ""
    except subprocess.TimeoutExpired:
        rc, msg = -9, f"timeout after {timeout:g} s (restart files, if any, let it resume)"
    except BaseException:  # Ctrl-C or SIGTERM: the run was ended with the runner
        _INTERRUPTED.add(rundir)
        raise
    finally:
        _RUNNING.discard(rundir)
    wall = time.time() - t0
    if _STOPPING.is_set() and rc == 0:
        rc, msg = -15, "interrupted: the runner was stopped (restart files, if any, let it resume)"
    text = (rundir / "run.out").read_text(errors="replace") if (rundir / "run.out").is_file() else ""
    if resumed and (rundir / log).is_file():
        with open(rundir / "log.liggghts", "a") as fh:
            fh.write((rundir / log).read_text(errors="replace"))
    if rc == 0 and re.search(r"^ERROR", text, re.M):
        rc = 1
    if rc != 0 and not msg:
        logged = (rundir / log).read_text(errors="replace") if (rundir / log).is_file() else ""
        msg = failure_message(text, logged)
        if rc < 0 and not LIGGGHTS_ERROR.search(msg):
            msg = f"ended by signal {-rc} ({signal.Signals(-rc).name})" + (f": {msg}" if msg else "")
    info = dict(
        rc=rc,
        wall_time=round(wall, 2),
        loop_time=round(loop_time(text), 2),
        nprocs=nprocs,
        resumed=resumed,
        command=" ".join(cmd),
        finished=time.strftime("%Y-%m-%dT%H:%M:%S"),
    )
    if rc == 0:
        (rundir / "failed.json").unlink(missing_ok=True)
        (rundir / "done.json").write_text(json.dumps(info, indent=1) + "\n")
    else:
        info["message"] = msg
        (rundir / "failed.json").write_text(json.dumps(info, indent=1) + "\n")
    return RunResult(rundir, rc, wall, resumed=resumed, message=msg, loop_time=info["loop_time"])


def run_many(
    dirs: Iterable[Path],
    nprocs: int = 1,
    jobs: int = 1,
    timeout: float | None = None,
    progress: bool = True,
    desc: str = "runs",
    force: bool = False,
) -> list[RunResult]:
    """Run directories ``jobs`` at a time (each with ``nprocs`` MPI ranks); failures are
    collected, not raised. A tqdm bar shows the progress. ``force``: run finished ones again."""
    dirs = list(dirs)
    if nprocs * jobs > (os.cpu_count() or 1) and os.environ.get("SPDEM_ALLOW_OVERSUBSCRIBE") != "1":
        print(f"spdem.scenes: note: {jobs} jobs x {nprocs} ranks on a {os.cpu_count()}-core machine", file=sys.stderr)
    bar = tqdm(total=len(dirs), desc=desc, unit="run", disable=not progress, file=sys.stderr)
    results: list[RunResult] = []
    with ThreadPoolExecutor(max_workers=max(1, jobs)) as pool:
        futs = {pool.submit(run_dir, d, nprocs, timeout, force): d for d in dirs}
        try:
            for f in as_completed(futs):
                d = futs[f]
                try:
                    r = f.result()
                except Exception as exc:  # noqa: BLE001 - report and go on
                    r = RunResult(d, 1, 0.0, message=f"{type(exc).__name__}: {exc}")
                results.append(r)
                state = "skipped" if r.skipped else ("ok" if r.ok else "FAILED")
                bar.set_postfix_str(f"{d.name}: {state}")
                bar.update(1)
        except BaseException:
            # SIGTERM (SystemExit from the handler) or Ctrl-C: the queued runs must not start
            # while the pool winds down, and the running ones end with their process groups
            for f in futs:
                f.cancel()
            end_children()
            raise
    bar.close()
    order = {d: i for i, d in enumerate(dirs)}
    results.sort(key=lambda r: order.get(r.rundir, 0))
    return results


def summary(results: list[RunResult]) -> str:
    lines = []
    for r in results:
        state = "skipped (done)" if r.skipped else ("ok" if r.ok else f"FAILED rc={r.rc}")
        extra = " resumed" if r.resumed else ""
        lines.append(
            f"  {r.rundir}: {state}{extra}  wall {r.wall:.1f} s"
            + (f"  -- {r.message}" if (r.message and not r.ok) else "")
        )
    nfail = sum(1 for r in results if not r.ok)
    lines.append(f"  {len(results)} runs, {nfail} failed")
    return "\n".join(lines)
