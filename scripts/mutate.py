#!/usr/bin/env python3
"""Mutation check of the contact model: break plugin/ (and the scene templates) on purpose, one small edit at a time,
and run the tests meant to notice. A mutant the tests do not kill is a survivor: a bug of that
kind would pass the suite.

Each mutant of tests/mutation/mutants.toml (id, file, the exact text to find, its replacement,
the tests that must catch it) is applied to a copy of plugin/ in a shadow checkout under
results/mutate/ (the repository itself is never edited), built there with its own LIGGGHTS build
copy (SPDEM_BUILD_VARIANT=mutate: the compiler cache is shared, so only the translation units
that include the edited file recompile), and its tests run against that binary (SPDEM_LIGGGHTS).
A mutant of templates/ or postprocess/ is not compiled: its tests render from the shadow (SPDEM_ROOT) and
import its package (PYTHONPATH).

    make mutate                                  # every mutant; prints the survivors, exit 1 if any
    .venv/bin/python scripts/mutate.py --list    # the mutants and their tests
    .venv/bin/python scripts/mutate.py --only creep-time-exponent-sign   # one mutant (ids: --list)

Results: results/mutate/summary.tsv (one line per mutant, rewritten as each one ends) and each
mutant's build and pytest logs in results/mutate/<id>/. An interrupted check resumes: a mutant
killed before with the same edit and tests is not run again (survivors are; --fresh runs all).
"""

from __future__ import annotations

import argparse
import hashlib
import os
import shutil
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import tomllib

ROOT = Path(__file__).resolve().parents[1]
MUTANTS = ROOT / "tests" / "mutation" / "mutants.toml"
OUT = ROOT / "results" / "mutate"
# what a shadow checkout needs to build: the plugin (mutated) and the build inputs (copied)
BUILD_INPUTS = ("scripts", "patches", "build-config")
# mutants of these folders are not compiled: the scenes render them (templates/), or the tests
# import them (postprocess/: the shadow's package first on PYTHONPATH)
RENDERED_ONLY = ("templates/", "postprocess/", "benchmarks/")


@dataclass(frozen=True)
class Mutant:
    id: str
    file: str
    find: str
    replace: str
    tests: tuple[str, ...]
    why: str

    @property
    def digest(self) -> str:
        text = "\0".join((self.file, self.find, self.replace, *self.tests))
        return hashlib.sha256(text.encode()).hexdigest()[:12]


class MutantError(Exception):
    """A mutant that cannot be applied as written (its text is not in the file exactly once)."""


def load_mutants(path: Path = MUTANTS) -> list[Mutant]:
    with open(path, "rb") as fh:
        data = tomllib.load(fh)
    mutants = []
    for entry in data.get("mutant", []):
        missing = {"id", "file", "find", "replace", "tests", "why"} - entry.keys()
        if missing:
            raise MutantError(f"{path}: mutant {entry.get('id', '?')} lacks {sorted(missing)}")
        mutants.append(
            Mutant(entry["id"], entry["file"], entry["find"], entry["replace"], tuple(entry["tests"]), entry["why"])
        )
    ids = [m.id for m in mutants]
    dup = sorted({i for i in ids if ids.count(i) > 1})
    if dup:
        raise MutantError(f"{path}: duplicate mutant ids {dup}")
    return mutants


def mutated_text(m: Mutant, root: Path = ROOT) -> str:
    """The file's text with the mutant's edit; the text to find must occur exactly once."""
    source = (root / m.file).read_text()
    n = source.count(m.find)
    if n != 1:
        raise MutantError(f"mutant {m.id}: the text to find occurs {n} times in {m.file} (must be once): {m.find!r}")
    return source.replace(m.find, m.replace)


def needs_build(m: Mutant) -> bool:
    """A mutant of the plugin or a patch is compiled; one of a scene template or of Python (the
    package, a benchmark script) is read from the shadow checkout, not built."""
    return not m.file.startswith(RENDERED_ONLY)


def shadow_checkout(m: Mutant, work: Path) -> Path:
    """A checkout with the build inputs and plugin/ of this repository, the mutant applied; for a
    template mutant, the repository's entries linked but the mutated folder (the tests then read
    it through SPDEM_ROOT, with the repository's binary)."""
    shadow = work / "checkout"
    if shadow.exists():
        shutil.rmtree(shadow)
    shadow.mkdir(parents=True)
    if needs_build(m):
        for name in (*BUILD_INPUTS, "plugin"):
            shutil.copytree(ROOT / name, shadow / name)
    else:
        top = m.file.split("/")[0]
        for entry in ROOT.iterdir():
            if entry.name not in (top, "results", ".git"):
                (shadow / entry.name).symlink_to(entry)
        shutil.copytree(ROOT / top, shadow / top)
    (shadow / m.file).write_text(mutated_text(m))
    return shadow


def build(shadow: Path, log: Path) -> bool:
    env = {**os.environ, "SPDEM_BUILD_VARIANT": "mutate"}
    with open(log, "w") as fh:
        rc = subprocess.run(
            ["bash", str(shadow / "scripts" / "build-liggghts.sh")], stdout=fh, stderr=subprocess.STDOUT, env=env
        ).returncode
    return rc == 0


def run_tests(tests: tuple[str, ...], binary: Path | None, log: Path, root: Path | None = None) -> int:
    """pytest on the mutant's tests (stopping at the first failure); returns pytest's exit code.
    ``root``: the checkout the scenes read their templates from (SPDEM_ROOT)."""
    env = dict(os.environ)
    if binary is not None:
        env["SPDEM_LIGGGHTS"] = str(binary)
    if root is not None:
        env["SPDEM_ROOT"] = str(root)
        env["PYTHONPATH"] = os.pathsep.join(filter(None, [str(root / "postprocess"), env.get("PYTHONPATH")]))
    cmd = [sys.executable, "-m", "pytest", "-x", "-q", "-p", "no:cacheprovider", *tests]
    with open(log, "w") as fh:
        fh.write("$ " + " ".join(cmd) + "\n")
        fh.flush()
        return subprocess.run(cmd, cwd=ROOT, stdout=fh, stderr=subprocess.STDOUT, env=env).returncode


def verdict(rc: int) -> str:
    # pytest: 0 all passed, 1 some failed; 2-5 interrupted, internal error, usage error, nothing collected
    return {0: "SURVIVED", 1: "killed"}.get(rc, f"error (pytest exit {rc})")


def read_summary(path: Path) -> dict[str, tuple[str, str, str]]:
    rows = {}
    if path.exists():
        for line in path.read_text().splitlines()[1:]:
            mid, digest, result, seconds = line.split("\t")[:4]
            rows[mid] = (digest, result, seconds)
    return rows


def write_summary(path: Path, rows: dict[str, tuple[str, str, str]], order: list[str]) -> None:
    lines = ["id\tdigest\tresult\tseconds"]
    lines += [f"{mid}\t{rows[mid][0]}\t{rows[mid][1]}\t{rows[mid][2]}" for mid in order if mid in rows]
    path.write_text("\n".join(lines) + "\n")


def check_all_apply(mutants: list[Mutant]) -> None:
    for m in mutants:
        mutated_text(m)
        for t in m.tests:
            if not (ROOT / t.split("::")[0]).exists():
                raise MutantError(f"mutant {m.id}: test {t} does not exist")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--only", action="append", default=[], metavar="ID", help="run this mutant only (repeatable)")
    ap.add_argument("--list", action="store_true", help="list the mutants and their tests, run nothing")
    ap.add_argument(
        "--check",
        action="store_true",
        help="only check that every mutant applies (its text found once) and its tests exist",
    )
    ap.add_argument("--fresh", action="store_true", help="run every mutant again, ignoring earlier results")
    ap.add_argument(
        "--no-baseline", action="store_true", help="skip running each mutant's tests against the unmutated build first"
    )
    args = ap.parse_args(argv)

    try:
        mutants = load_mutants()
        check_all_apply(mutants)
    except MutantError as e:
        print(f"[mutate] ERROR: {e}", file=sys.stderr)
        return 2
    if args.list:
        for m in mutants:
            print(f"{m.id}\n    {m.file}: {m.find!r} -> {m.replace!r}\n    tests: {' '.join(m.tests)}\n    {m.why}")
        return 0
    if args.check:
        print(f"[mutate] {len(mutants)} mutants apply; their tests exist")
        return 0
    unknown = sorted(set(args.only) - {m.id for m in mutants})
    if unknown:
        print(f"[mutate] ERROR: no mutant {unknown}; see --list", file=sys.stderr)
        return 2
    chosen = [m for m in mutants if not args.only or m.id in args.only]

    OUT.mkdir(parents=True, exist_ok=True)
    summary = OUT / "summary.tsv"
    rows = {} if args.fresh else read_summary(summary)
    order = [m.id for m in mutants]

    if not args.no_baseline:
        tests = tuple(dict.fromkeys(t for m in chosen for t in m.tests))
        print(f"[mutate] baseline: the mutants' tests against the unmutated build/bin/liggghts ({len(tests)} files)")
        rc = run_tests(tests, None, OUT / "baseline.log")
        if rc != 0:
            print(
                f"[mutate] ERROR: the tests fail without a mutant (pytest exit {rc}); see {OUT / 'baseline.log'}",
                file=sys.stderr,
            )
            return 2

    start = time.time()
    for k, m in enumerate(chosen, 1):
        if m.id in rows and rows[m.id][0] == m.digest and rows[m.id][1] == "killed":
            print(f"[mutate] {k}/{len(chosen)} {m.id}: killed (earlier result; --fresh to run again)")
            continue
        t0 = time.time()
        work = OUT / m.id
        work.mkdir(parents=True, exist_ok=True)
        print(f"[mutate] {k}/{len(chosen)} {m.id}: building ...", flush=True)
        try:
            shadow = shadow_checkout(m, work)
        except MutantError as e:  # the model changed under a running check
            rows[m.id] = (m.digest, "error (does not apply)", "0")
            write_summary(summary, rows, order)
            print(f"[mutate] {k}/{len(chosen)} {m.id}: {e}", flush=True)
            continue
        if not needs_build(m):
            print(f"[mutate] {k}/{len(chosen)} {m.id}: testing ({' '.join(m.tests)}) ...", flush=True)
            result = verdict(run_tests(m.tests, ROOT / "build" / "bin" / "liggghts", work / "pytest.log", shadow))
        elif not build(shadow, work / "build.log"):
            result = "build failed"
        else:
            print(f"[mutate] {k}/{len(chosen)} {m.id}: testing ({' '.join(m.tests)}) ...", flush=True)
            result = verdict(run_tests(m.tests, shadow / "build" / "bin" / "liggghts", work / "pytest.log"))
        rows[m.id] = (m.digest, result, f"{time.time() - t0:.0f}")
        write_summary(summary, rows, order)
        print(f"[mutate] {k}/{len(chosen)} {m.id}: {result} ({time.time() - t0:.0f} s)", flush=True)

    done = [m for m in chosen if m.id in rows]
    survivors = [m for m in done if rows[m.id][1] == "SURVIVED"]
    broken = [m for m in done if rows[m.id][1] not in ("SURVIVED", "killed")]
    print(
        f"[mutate] {len(done)} mutants, {len(done) - len(survivors) - len(broken)} killed, "
        f"{len(survivors)} survived, {len(broken)} not judged; {time.time() - start:.0f} s (summary: {summary})"
    )
    for m in survivors:
        print(f"[mutate] SURVIVOR {m.id}: {m.why}")
    for m in broken:
        print(f"[mutate] NOT JUDGED {m.id}: {rows[m.id][1]} (logs: {OUT / m.id})")
    return 1 if survivors or broken else 0


if __name__ == "__main__":
    sys.exit(main())
