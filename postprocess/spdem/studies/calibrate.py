"""Calibrate a parameter set at the resolution it runs at (optuna, resumable).

    python -m spdem.scenes calibrate --fitted-set reduced5 --resolution 5 --trials 150

Two stages, each a measurement against the paper's numbers (spdem.targets):

1. Structure (``--bed``; skipped at the paper's resolution, where nothing is fitted to the
   bed): the smooth-envelope templates' offset e (tops at R + e r_i) is fitted so that the
   settled bed's initial porosity is the paper's 0.41: beds of 136 agglomerates settled at
   e = 0 and e = 0.3, then at the e interpolated between them (eq. 6 is close to linear in
   e), each one ``bed_generation`` run (4 minutes on one core at 5 per radius).
2. Bond parameters: an optuna study (TPE sampler, SQLite storage in the study folder, so an
   interrupted calibration resumes where it stopped; a progress bar) over the
   micro-parameters the resolution may change (``SPACE``): each trial renders and runs the
   tensile test (to 10 % strain) and the compression (to 42 %) with the trial's values and
   scores them against the targets (``TARGETS``): the sum over targets of
   (relative error / tolerance)^2; a target is met when that ratio is at most 1.

At the paper's resolution (10) Table 1's K_N, R_NB, R_TB and mu are kept and only what the
paper leaves open is searched (K_T/K_N, strength scatter, rolling stiffness, damping). The
best trial is written as the set ``sets/NAME.toml`` (an existing one is refused without ``--force``,
before anything is made) with its templates, and the study's table
(``trials.csv``, ``trials.md``) and plot (``trials.png``: each target's error against the
trial, and the trade-off between the tensile and the compression errors).
"""

from __future__ import annotations

import csv
import json
import math
import sys
import tempfile
import threading
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

import numpy as np

from spdem.checkout import ROOT, SETS_DIR
from spdem.measurements.run_numbers import bed_numbers
from spdem.outputs.plots import pyplot
from spdem.running.runner import run_dir, stopping
from spdem.scenes.errors import SceneError
from spdem.scenes.material import PAPER_KN, PAPER_MU, PAPER_R_AGG, PAPER_R_SUB, PAPER_RNB, PAPER_RTB, Material, material
from spdem.scenes.render import render
from spdem.scenes.schema import LAW_PARAMETERS
from spdem.scenes.sets import load_set, template_key, write_set
from spdem.scenes.template_library import make_smooth_templates
from spdem.studies.specimens import measure_specimens
from spdem.studies.structure import recipe_templates
from spdem.targets import ACCEPTANCE, PAPER, TARGETS, fitted_keys


def shipped_twins(templates: dict[str, Path]) -> dict[str, Path]:
    """The templates, each replaced by a byte-identical one of another shipped folder
    (templates/agglomerates/*/: the same resolution and envelope as another set's, e.g. a
    study of more laws at reduced5's structure), whose own copy is then deleted: one file
    for one structure."""
    out = dict(templates)
    for key, path in templates.items():
        twin = next(
            (
                f
                for f in sorted(path.parent.parent.glob(f"*/{path.name}"))
                if f.parent != path.parent and f.read_bytes() == path.read_bytes()
            ),
            None,
        )
        if twin is not None:
            path.unlink()
            out[key] = twin
    for folder in {p.parent for p in templates.values()}:
        if folder.is_dir() and not any(folder.iterdir()):
            folder.rmdir()
    return out


# --------------------------------------------------------------------------- search spaces
@dataclass(frozen=True)
class Dim:
    """One searched parameter: scene parameter ``name`` = ``factor`` x the base value (log
    scale between lo and hi) when ``relative``, else the value itself."""

    name: str
    lo: float
    hi: float
    log: bool = True
    relative: bool = False


SPACE_COARSE = [  # a coarse resolution: every micro-parameter may be re-fitted
    Dim("kn", 0.3, 3.0, relative=True),
    Dim("rnb", 0.3, 3.0, relative=True),
    Dim("rtb", 0.1, 3.0, relative=True),
    Dim("kt_ratio", 0.03, 1.0),
    Dim("strength_weibull", 1.0, 15.0),
    Dim("rolling_factor", 0.01, 1.0),
]
SPACE_PAPER = [  # the paper's resolution: Table 1 kept, only what the paper leaves open
    Dim("kt_ratio", 0.03, 1.0),
    Dim("strength_weibull", 1.0, 15.0),
    Dim("rolling_factor", 0.01, 1.0),
    Dim("restitution", 0.3, 0.9, log=False),
]


# ``--laws creep``: the bonds' Bingham-Maxwell creep (hooke_bond.md) searched too, so that a
# tensile curve may bend (yield) well before its maximum; tau0 from 100 contact times of the
# coarsest resolution (t_c = 20 us at 5 per radius, shorter when finer) to the test's own time
# (3 % strain in 12 ms); the yield as a fraction of the strengths; the stretch at which a crept
# bond breaks (it bounds the elongation).
CREEP_TIME = Dim("creep_time", 2.0e-3, 0.1)
CREEP_MAX_STRETCH = Dim("creep_max_stretch", 0.02, 0.5)
SPACE_CREEP = [CREEP_TIME, Dim("creep_yield", 0.0, 0.5, log=False), CREEP_MAX_STRETCH]
# fixed with creep: linear (n = 1), and tau = tau0 f^-0.5, the contact time's own temperature
# scaling (100 contact times at every temperature); the specimens at 30 C (f = 1) cannot fit q
CREEP_FIXED = {"creep_exponent": -0.5, "creep_stress_exponent": 1.0}
# ``--laws bingham``: the same with the yield at least 0.3 of the strengths, so that a bond under
# a lasting load below it holds (with ``creep`` the fit chose a yield near 0: a Maxwell bond
# whose strength is viscous, proportional to the pull speed; docs/validation.md)
SPACE_BINGHAM = [CREEP_TIME, Dim("creep_yield", 0.3, 0.9, log=False), CREEP_MAX_STRETCH]
# ``--laws hardening``: elasto-plastic bonds with linear hardening (bondCreepHardening h): a short
# tau (100-500 contact times, against the test's 12 ms) makes the flow nearly rate-independent,
# the yield (0.1-0.6 of the strengths) bends the curve and the hardening (0.03-3 K_N) lets it
# rise on to the bonds' strength
SPACE_HARDENING = [
    Dim("creep_time", 2.0e-3, 1.0e-2),
    Dim("creep_yield", 0.1, 0.6, log=False),
    Dim("creep_hardening", 0.03, 3.0),
    CREEP_MAX_STRETCH,
]
# every law here is one range of the bonds' creep: a study searches one of them
LAWS = {
    "creep": (SPACE_CREEP, CREEP_FIXED),
    "bingham": (SPACE_BINGHAM, CREEP_FIXED),
    "hardening": (SPACE_HARDENING, CREEP_FIXED),
}


def space_for(resolution: float, laws: tuple[str, ...] = ()) -> list[Dim]:
    base = SPACE_PAPER if math.isclose(resolution, PAPER_R_AGG / PAPER_R_SUB) else SPACE_COARSE
    if len(set(LAWS) & set(laws)) > 1:
        raise SceneError(
            "laws",
            "creep, bingham and hardening are one law (the bonds' creep) searched over different ranges: give one",
        )
    return base + [d for law in laws for d in law_space(law)[0]]


def law_space(law: str) -> tuple[list[Dim], dict[str, float]]:
    """The searched dimensions and the fixed values of an extra law (``--laws``)."""
    if law not in LAWS:
        raise SceneError("laws", f"unknown law {law!r}: one of {', '.join(LAWS)}")
    return LAWS[law]


def scale_values(resolution: float) -> dict[str, Any]:
    if math.isclose(resolution, PAPER_R_AGG / PAPER_R_SUB):
        return {"scale": "paper"}
    return {"scale": "reduced", "sub_per_radius": float(resolution)}


def base_material(resolution: float) -> Material:
    sv = scale_values(resolution)
    return material(sv["scale"], sv.get("sub_per_radius"))


def trial_values(dims: list[Dim], suggest: Callable[[Dim], float], mat: Material) -> dict[str, Any]:
    """Scene parameter values of a trial (relative dimensions times the base material's)."""
    base = {"kn": mat.kn, "rnb": mat.rnb, "rtb": mat.rtb}
    out: dict[str, Any] = {}
    for d in dims:
        x = suggest(d)
        out[d.name] = x * base[d.name] if d.relative else x
    return out


# --------------------------------------------------------------------------- one trial
FAILED_SCORE = 1.0e3  # a trial whose runs or analysis failed


def score(numbers: dict[str, float | None]) -> tuple[float, dict[str, float]]:
    errors = {t.name: t.error(numbers.get(t.name)) for t in TARGETS}
    return float(sum(e * e for e in errors.values())), errors


# --------------------------------------------------------------------------- the bed stage
def bed_porosity(rundir: Path) -> float:
    """Initial porosity of a settled bed run: eq. 6 with H_bed the highest sub-particle top
    (where a plate laid on the bed rests), as the deck's final BED line gives it."""
    return float(bed_numbers(rundir)["numbers"]["porosity"])


def fit_envelope(
    resolution: float,
    work: Path,
    target: float,
    log: Callable[[str], None],
    timeout: float | None = 7200,
    max_beds: int = 5,
) -> tuple[float, list[tuple[float, float]]]:
    """Envelope offset e giving the bed's initial porosity ``target`` (module notes, stage 1):
    beds at e = 0 and 0.3, then interpolated offsets until one is within half the porosity's
    tolerance of the target (at most ``max_beds`` beds); the closest of the interpolated ones."""
    sv = scale_values(resolution)
    spr = sv.get("sub_per_radius")

    def porosity_at(e: float) -> float:
        d = work / f"bed_envelope{e:.4f}"
        if not (d / "done.json").is_file():
            made = make_smooth_templates(
                sv["scale"], spr, install=False, out=d / "template", envelope=e, names=["sphere_R5.5mm"]
            )
            render("bed_generation", {**sv, "template": made["sphere_R5.5mm"]["template"], "max_time": 0.15}, d)
            t0 = time.time()
            r = run_dir(d, timeout=timeout, force=True)
            if not r.ok:
                raise SceneError("calibrate", f"bed run {d} failed: {r.message}")
            log(f"bed at envelope {e:g}: {time.time() - t0:.0f} s")
        p = bed_porosity(d)
        log(f"bed at envelope {e:g}: initial porosity {p:.4f}")
        return p

    points = [(0.0, porosity_at(0.0)), (0.3, porosity_at(0.3))]
    close = 0.5 * ACCEPTANCE["bed_initial_porosity"]
    while len(points) < max_beds:
        e = next_envelope(points, target)
        e_built = buildable_envelope(sv["scale"], spr, round(e, 4))
        if e_built != round(e, 4):
            log(
                f"envelope {e:.4f} (interpolated for porosity {target:g}) cannot be built: its interior does not fit "
                f"inside the shell; using the nearest that can, {e_built:g}"
            )
        if any(abs(e_built - x) < 1e-4 for x, _ in points):
            break
        points.append((e_built, porosity_at(e_built)))
        if abs(points[-1][1] - target) <= close:
            break
    best = min(points[2:] or points, key=lambda q: abs(q[1] - target))
    return best[0], points


def next_envelope(points: list[tuple[float, float]], target: float) -> float:
    """The offset interpolated for ``target`` between the nearest measured offsets below and
    above it (the porosity rises with the offset, not linearly), else from the two closest."""
    below = [q for q in points if q[1] <= target]
    above = [q for q in points if q[1] > target]
    if below and above:
        (e0, p0), (e1, p1) = max(below, key=lambda q: q[1]), min(above, key=lambda q: q[1])
    else:
        (e0, p0), (e1, p1) = sorted(points, key=lambda q: abs(q[1] - target))[:2]
    return float(np.clip(e0 + (target - p0) * (e1 - e0) / (p1 - p0), -0.5, 1.0))


def bed_comment(envelope: float, bed_points: list[tuple[float, float]], target: float) -> list[str]:
    """The set header's line on the bed stage: the porosity of the bed settled at the chosen
    envelope and whether it is within the target's tolerance (none without a bed stage)."""
    at = [p for e, p in bed_points if math.isclose(e, envelope, abs_tol=1e-9)]
    if not at:
        return []
    tol = ACCEPTANCE["bed_initial_porosity"]
    verdict = "met" if abs(at[0] - target) <= tol else f"missed by {abs(at[0] - target) - tol:.2g}"
    return [
        f"Bed: initial porosity {at[0]:.5f} at envelope {envelope:g} r_i against {target:g} +- {tol:g} ({verdict}; "
        f"{len(bed_points)} beds settled)."
    ]


def keep_study_of_envelope(out: Path, envelope: float, log: Callable[[str], None]) -> None:
    """A study's trials were run on the templates of one envelope offset (recorded in the study):
    when the offset has changed (the bed stage refined it), the old study is moved aside, not
    mixed with new trials."""
    import optuna

    db = out / "study.db"
    if not db.is_file():
        return
    url = f"sqlite:///{db}"
    old = [
        optuna.load_study(study_name=s.study_name, storage=url).user_attrs.get("envelope")
        for s in optuna.get_all_study_summaries(url)
    ]
    if all(e is None or abs(e - envelope) < 1e-9 for e in old):  # None: a study from before the record, kept
        return
    aside = out / f"study_envelope{old[0] if old and old[0] is not None else 'unknown'}.db"
    db.rename(aside)
    if (out / "trials").is_dir():
        (out / "trials").rename(out / f"trials_{aside.stem.split('_', 1)[1]}")
    log(
        f"the study's trials were made at envelope {old[0]} (not {envelope:g}): moved aside to {aside}; a new study starts"
    )


def buildable_envelope(scale: str, sub_per_radius: float | None, e: float, steps: int = 6) -> float:
    """``e`` if all the smooth templates can be built with tops at R + e r_i; else the
    buildable offset nearest to it between e and 0 (bisection; a negative offset shrinks the
    shell until the interior sub-particles no longer fit inside it)."""

    def ok(x: float) -> bool:
        with tempfile.TemporaryDirectory() as tmp:
            try:
                make_smooth_templates(scale, sub_per_radius, install=False, out=Path(tmp), envelope=x)
            except SceneError:
                return False
        return True

    if ok(e):
        return e
    good, bad = 0.0, e
    for _ in range(steps):
        mid = round(0.5 * (good + bad), 4)
        good, bad = (mid, bad) if ok(mid) else (good, mid)
    return good


# --------------------------------------------------------------------------- the study
def _table_rows(study) -> list[dict[str, Any]]:
    import optuna

    rows = []
    for tr in study.trials:
        if tr.state != optuna.trial.TrialState.COMPLETE or "numbers" not in tr.user_attrs:
            continue
        row = {"trial": tr.number, "score": tr.value}
        row.update({k: v for k, v in tr.user_attrs.get("values", {}).items()})
        row.update({f"{k}": v for k, v in tr.user_attrs.get("numbers", {}).items()})
        row.update({f"err_{k}": v for k, v in tr.user_attrs.get("errors", {}).items()})
        row["wall_s"] = tr.user_attrs.get("wall")
        rows.append(row)
    return rows


def write_trials_after_each(out: Path) -> Callable[[Any, Any], None]:
    """An optuna callback writing the trials table after every trial, one thread at a time
    (the trials of ``--jobs`` > 1 end in their own threads; matplotlib is not thread-safe: two
    plots at once broke its tick labels' parser and ended a study without its set)."""
    lock = threading.Lock()

    def callback(study, _trial) -> None:
        with lock:
            write_trials(study, out)

    return callback


def write_trials(study, out: Path) -> Path | None:
    """trials.csv (every complete trial), trials.md (the best 15), trials.png."""
    rows = _table_rows(study)
    if not rows:
        return None
    keys: list[str] = []
    for r in rows:
        keys += [k for k in r if k not in keys]
    with open(out / "trials.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=keys)
        w.writeheader()
        w.writerows(rows)
    best = sorted(rows, key=lambda r: r["score"])[:15]
    cols = ["trial", "score"] + [t.name for t in TARGETS]
    lines = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    for r in best:
        lines.append("| " + " | ".join(_fmt(r.get(c)) for c in cols) + " |")
    (out / "trials.md").write_text(
        "Best trials (score = sum of (error / tolerance)^2; columns: measured values)\n\n" + "\n".join(lines) + "\n"
    )
    _plot_trials(rows, out / "trials.png")
    return out / "trials.csv"


def study_count(trials: list, measured: list) -> str:
    """How many trials a study holds: those measured, and those that were not (interrupted by a
    signal, or failed and scored FAILED_SCORE), e.g. '100 trials measured, 4 not'."""
    rest = len(trials) - len(measured)
    return f"{len(measured)} trials measured" + (f", {rest} not (interrupted or failed)" if rest else "")


def _fmt(x: Any) -> str:
    if x is None:
        return "-"
    if isinstance(x, float):
        return f"{x:.4g}"
    return str(x)


def _plot_trials(rows: list[dict[str, Any]], path: Path) -> None:
    plt = pyplot()
    fig, (a, b) = plt.subplots(1, 2, figsize=(12, 4.6))
    n = np.array([r["trial"] for r in rows])
    for t in TARGETS:
        e = np.array([abs(r.get(f"err_{t.name}", np.nan)) for r in rows], float)
        a.semilogy(n, np.maximum(e, 1e-3), ".", ms=4, label=t.name)
    a.axhline(1.0, color="k", lw=0.8, ls="--")
    a.set_xlabel("trial")
    a.set_ylabel("|error| / tolerance (met below 1)")
    a.legend(fontsize=7)
    tens = np.array(
        [
            math.sqrt(
                sum(
                    r.get(f"err_{k}", 0.0) ** 2
                    for k in ("tensile_max", "tensile_strain_at_max", "tensile_yield", "tensile_elongation")
                )
            )
            for r in rows
        ]
    )
    comp = np.array(
        [
            math.sqrt(sum(r.get(f"err_{k}", 0.0) ** 2 for k in ("compression_plateau", "compression_whole")))
            for r in rows
        ]
    )
    sc = b.scatter(tens, comp, c=n, s=12, cmap="viridis")
    front = _pareto(tens, comp)
    b.plot(tens[front], comp[front], "r-", lw=1, label="trade-off (Pareto front)")
    b.set_xscale("log")
    b.set_yscale("log")
    b.set_xlabel("tensile error (root sum of squares / tolerance)")
    b.set_ylabel("compression error")
    b.legend(fontsize=8)
    fig.colorbar(sc, ax=b, label="trial")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _pareto(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    order = np.argsort(x)
    front, best = [], math.inf
    for i in order:
        if y[i] < best:
            front.append(i)
            best = y[i]
    return np.array(front, dtype=int)


def check_set_name(fitted_set: str, sets_dir: Path = SETS_DIR, force: bool = False) -> Path:
    """The set file a calibration writes, ``sets_dir/NAME.toml``; a SceneError (before anything
    is written) when it exists and ``force`` is not given: a shipped, calibrated set is never
    written over by a study of another length (a resumed study that has written its set once
    needs ``force`` to write it again)."""
    if not fitted_set or fitted_set != Path(fitted_set).name or fitted_set.startswith("."):
        raise SceneError(
            "fitted-set", f"{fitted_set!r} is not a set name (a file name without folder or suffix, e.g. my5)"
        )
    path = Path(sets_dir) / f"{fitted_set}.toml"
    if path.exists() and not force:
        raise SceneError(
            "fitted-set",
            f"{path} exists: give a new name (--fitted-set NAME), or --force to write the "
            "study's best trial over it; nothing was written",
        )
    return path


def calibrate(
    fitted_set: str,
    resolution: float,
    trials: int,
    out: Path,
    jobs: int = 1,
    seed: int = 1,
    bed: bool = True,
    envelope: float | None = None,
    sets_dir: Path = SETS_DIR,
    progress: bool = True,
    timeout: float | None = 3600,
    enqueue: list[dict[str, float]] | None = None,
    enqueue_file: str | None = None,
    executor: Any = None,
    laws: tuple[str, ...] = (),
    force: bool = False,
    envelope_of: str | None = None,
    recipe: str = "smooth",
) -> dict[str, Any]:
    """Both stages (module notes); returns the summary written to ``out/calibration.json``.
    ``envelope_of``: skip the bed stage, take that set's envelope offset (``envelope`` must
    then be None); the new set is fitted to the bed's porosity through it when that set was
    (its ``fitted_to``: the chain is kept, not lost).
    ``executor`` (executors.py): where each trial's two specimens run (None: here); the
    bed stage's few runs always run here. ``laws``: extra bond laws searched too (``LAWS``;
    none: the paper's model). ``force``: write over an existing ``sets_dir/NAME.toml``
    (without it such a set is refused before anything is made: ``check_set_name``).
    ``recipe``: the templates' structure (spdem.scenes.recipes; docs/structure.md): ``smooth``
    (the default, whose envelope offset the bed stage fits) or another recipe, seed 1, whose
    templates are taken as built (no bed stage, no offset)."""
    import optuna

    set_path = check_set_name(fitted_set, sets_dir, force)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    logf = open(out / "calibrate.log", "a")

    def log(msg: str) -> None:
        line = f"[calibrate {time.strftime('%H:%M:%S')}] {msg}"
        print(line, file=sys.stderr, flush=True)
        logf.write(line + "\n")
        logf.flush()

    sv = scale_values(resolution)
    paper_scale = sv["scale"] == "paper"
    mat = base_material(resolution)
    t_start = time.time()

    # ---- stage 1: structure
    bed_points: list[tuple[float, float]] = []
    bed_through: list[str] = []  # the fitted_to entry of the bed's porosity when the envelope's set was fitted to it
    if envelope_of is not None:
        if envelope is not None:
            raise SceneError("envelope", "give the envelope offset or the set to take it from, not both")
        src = load_set(envelope_of)
        if "envelope" not in src.meta:
            raise SceneError("envelope", f"set {src.name} ({src.path}) records no envelope offset")
        envelope = float(src.meta["envelope"])
        if "bed_initial_porosity" in fitted_keys(list(src.meta.get("fitted_to", []))):
            bed_through = [
                f"bed_initial_porosity (through {src.name}'s envelope offset {envelope:g}: its templates, fitted to it)"
            ]
    if recipe != "smooth" and (envelope is not None or envelope_of is not None):
        raise SceneError("recipe", f"an envelope offset belongs to the smooth recipe, not to {recipe!r}")
    envelope_given = envelope is not None
    if recipe != "smooth":
        envelope = 0.0
    if envelope is None:
        if bed and not paper_scale:
            envelope, bed_points = fit_envelope(resolution, out / "bed", PAPER.bed_initial_porosity, log)
        else:
            envelope = 0.0
    tdir = sets_dir.parent / "templates" / "agglomerates" / fitted_set
    if recipe == "smooth":
        made = make_smooth_templates(sv["scale"], sv.get("sub_per_radius"), install=False, out=tdir, envelope=envelope)
        templates = shipped_twins(
            {template_key(m["shape"], m["nominal_radius"]): Path(m["template"]) for m in made.values()}
        )
    else:
        built = recipe_templates(tdir, recipe, 1, sv["scale"], sv.get("sub_per_radius"))
        templates = {k: Path(m["template"]) for k, m in built.items()}
    log(f"templates (envelope {envelope:g}): {sorted({str(p.parent) for p in templates.values()})}")

    # ---- stage 2: bond parameters
    laws = tuple(laws)
    dims = space_for(resolution, laws)
    keep_study_of_envelope(out, envelope, log)
    storage = optuna.storages.RDBStorage(
        f"sqlite:///{out / 'study.db'}",
        heartbeat_interval=60,
        grace_period=180,
        heartbeat_stale_trial_callback=optuna.storages.RetryHeartbeatStaleTrialCallback(max_retry=1),
    )
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    study = optuna.create_study(
        study_name=fitted_set,
        storage=storage,
        load_if_exists=True,
        direction="minimize",
        sampler=optuna.samplers.TPESampler(seed=seed, multivariate=True, n_startup_trials=min(20, trials)),
    )
    if study.user_attrs.get("laws", []) != list(laws) and study.trials:
        raise SceneError(
            "laws",
            f"the study in {out} searched the laws {study.user_attrs.get('laws', [])}, "
            f"not {list(laws)}: give another --out or --fitted-set",
        )
    study.set_user_attr("envelope", envelope)
    study.set_user_attr("laws", list(laws))
    fixed = {**sv, "shear_yield": True, "twisting_factor": 0.5}
    for law in laws:
        fixed.update(law_space(law)[1])
    known = {json.dumps(t.params, sort_keys=True) for t in study.trials}
    for params in enqueue or []:  # start points given by hand (e.g. from a bundle-model estimate)
        if json.dumps(params, sort_keys=True) not in known:
            study.enqueue_trial(params)
            log(f"enqueued {params}")

    def objective(trial: "optuna.Trial") -> float:
        def suggest(d: Dim) -> float:
            return trial.suggest_float(d.name + ("_factor" if d.relative else ""), d.lo, d.hi, log=d.log)

        values = {**fixed, **trial_values(dims, suggest, mat)}
        t0 = time.time()
        try:
            numbers = measure_specimens(
                out / "trials" / f"{trial.number:04d}", values, templates, timeout=timeout, executor=executor
            )
        except Exception as exc:  # noqa: BLE001 - a run or its analysis failed: a bad region, scored so
            if stopping():  # stopped by a signal: not a result; the trial stays unfinished (resumed)
                raise
            trial.set_user_attr("values", {k: v for k, v in values.items() if k not in sv})
            trial.set_user_attr("failure", f"{type(exc).__name__}: {exc}"[:500])
            log(f"trial {trial.number} failed ({type(exc).__name__}: {str(exc)[:200]}); scored {FAILED_SCORE:g}")
            return FAILED_SCORE
        total, errors = score(numbers)
        trial.set_user_attr("values", {k: v for k, v in values.items() if k not in sv})
        trial.set_user_attr("numbers", numbers)
        trial.set_user_attr("errors", errors)
        trial.set_user_attr("wall", round(time.time() - t0, 1))
        return total

    done = len([t for t in study.trials if t.state == optuna.trial.TrialState.COMPLETE])
    if done < trials:
        log(f"study {out / 'study.db'}: {done} trials done, running {trials - done} more ({jobs} at a time)")
        study.optimize(
            objective,
            n_trials=trials - done,
            n_jobs=jobs,
            show_progress_bar=progress,
            catch=(RuntimeError, SceneError),
            callbacks=[write_trials_after_each(out)],  # the table so far, after every trial
        )
    write_trials(study, out)
    measured = [t for t in study.trials if t.state == optuna.trial.TrialState.COMPLETE and "numbers" in t.user_attrs]
    if not measured:
        raise SceneError(
            "calibrate",
            f"no trial of the study in {out} was measured (each failed: see {out / 'calibrate.log'}"
            f" and the trials' run.out); no set written",
        )
    best = min(measured, key=lambda t: t.value)
    values = {**fixed, **best.user_attrs["values"]}
    numbers, errors = best.user_attrs["numbers"], best.user_attrs["errors"]
    log(
        f"best trial {best.number}: score {best.value:.3g}; "
        + ", ".join(f"{k} {_fmt(numbers.get(k))} ({errors[k]:+.2f})" for k in errors)
    )

    # ---- the set
    fitted = [t.name for t in TARGETS] + (
        ["bed_initial_porosity (through the envelope offset)"] if bed_points else bed_through
    )
    params = {
        k: values[k]
        for k in (
            "scale",
            "sub_per_radius",
            "kn",
            "rnb",
            "rtb",
            "mu",
            "kt_ratio",
            "restitution",
            "rolling_factor",
            "twisting_factor",
            "shear_yield",
            "strength_weibull",
            "strength_seed",
            *LAW_PARAMETERS,
        )
        if k in values
    }
    if paper_scale:
        params.update(kn=PAPER_KN, rnb=PAPER_RNB, rtb=PAPER_RTB)
    params.setdefault("mu", PAPER_MU)
    params.setdefault("restitution", 0.5)
    params.setdefault("strength_seed", 1)
    params["bed_restitution"] = 0.3
    meta = {
        "name": fitted_set,
        "resolution": float(resolution),
        "fitted_to": fitted,
        "made_by": f"python -m spdem.scenes calibrate --fitted-set {fitted_set} --resolution {resolution:g} --trials {trials}"
        + (f" --envelope-of {envelope_of}" if envelope_of else f" --envelope {envelope:g}" if envelope_given else "")
        + "".join(f" --laws {law}" for law in laws)
        + (f" --enqueue {enqueue_file}" if enqueue_file else "")
        + (f" --recipe {recipe}" if recipe != "smooth" else ""),
        "note": (
            "Table 1 kept (K_N, R_NB, R_TB, mu); fitted: what the paper leaves open"
            if paper_scale
            else "every micro-parameter re-fitted at this resolution (Table 1 rescaled as the start)"
        )
        + (
            "; bond creep searched too (tau0, yield, max stretch; n = 1 and q = -0.5 fixed, not fitted: "
            "the specimens run at 30 C)"
            if set(LAWS) & set(laws)
            else ""
        ),
        "envelope": envelope,
        "recipe": recipe,
        "best_trial": best.number,
        "score": round(best.value, 4),
    }
    met = [t.name for t in TARGETS if abs(errors[t.name]) <= 1.0]
    missed = [
        f"{t.name} ({_fmt(numbers.get(t.name))} against {t.paper:g})" for t in TARGETS if abs(errors[t.name]) > 1.0
    ]
    comments = [
        f"Parameter set {fitted_set}: calibrated at {resolution:g} sub-particle radii per agglomerate radius.",
        "Fitted to: " + ", ".join(fitted) + ".",
        "Met: " + (", ".join(met) or "none") + "; missed: " + (", ".join(missed) or "none") + ".",
        "Best trial's numbers: " + ", ".join(f"{k} {_fmt(numbers.get(k))}" for k in errors) + ".",
        *bed_comment(envelope, bed_points, PAPER.bed_initial_porosity),
        *(
            [
                f"Structure: envelope {envelope:g} r_i given (not fitted in this study)"
                + (
                    f": {envelope_of}'s" + (", fitted to the bed's initial porosity." if bed_through else ".")
                    if envelope_of
                    else "."
                )
            ]
            if envelope_given
            else []
        ),
        f"Study: {out} ({study_count(study.trials, measured)}). Regenerate: make calibrate.",
    ]
    # template paths relative to the repository when they are in it (the shipped sets), else absolute
    path = write_set(
        set_path,
        meta,
        params,
        {
            k: str(v.resolve().relative_to(ROOT.resolve()))
            if v.resolve().is_relative_to(ROOT.resolve())
            else str(v.resolve())
            for k, v in templates.items()
        },
        comments,
    )
    summary = dict(
        set=str(path),
        envelope=envelope,
        bed_points=bed_points,
        best_trial=best.number,
        score=best.value,
        numbers=numbers,
        errors=errors,
        values=values,
        trials=len(study.trials),
        wall_s=round(time.time() - t_start, 1),
    )
    (out / "calibration.json").write_text(json.dumps(summary, indent=1, default=str) + "\n")
    log(f"wrote {path}")
    logf.close()
    return summary
