"""Post-processing of the scene runs: numbers beside the paper's, plots, pictures, report.

``postprocess(work, out)`` reads the run directories that ``pipeline.demo`` made
(``agglomerates/*``, ``tensile``, ``compression``, ``bed_generation``,
``bed_compression/*``) from their ``fix print`` tables, dumps and outputs, and writes
into ``out``:

- ``summary.md`` and ``summary.json``: the measured numbers beside the paper's;
- ``plots/``: stress-strain (tensile, compression), broken bonds, porosity against
  time per temperature, final porosity against load (spdem.plots);
- ``pictures/``: the bed coloured by agglomerate, one agglomerate across loads, the
  specimens coloured by broken bonds (spdem.render; skipped with a note if no
  off-screen OpenGL is available);
- ``report/report.md``: spdem's report (spdem.report.build_report) of the same data.

Definitions: tensile stress = mean of the two end forces / (pi R^2), strain = (L - L0)/L0;
compression stress = mean plate force / (pi R^2), strain = (H0 - gap)/H0; bed porosity by
eq. 6 from the bed height (plate height when loaded, else the mean of the columns'
highest sub-particle tops); final porosity = last value of a run that met its
steady-state criterion (the deck's own check; ``steady`` False otherwise).
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from spdem.targets import PAPER


def read_table(path: Path, series: bool = True) -> dict[str, np.ndarray]:
    """Columns of a ``fix print`` table whose first line holds the names.

    Title lines repeated further down (a resumed run appends its own) are skipped. With
    ``series`` (and a ``step`` column) the rows form one time series: a row repeating the
    step of the row before (a new run starting on an output step) is dropped, and where the
    step goes back (a run resumed from an earlier restart file) the earlier rows from that
    step on are replaced by the resumed ones."""
    path = Path(path)
    lines = path.read_text(errors="replace").splitlines()
    if not lines:
        raise ValueError(f"{path}: empty table")
    names = lines[0].lstrip("#").split()
    rows: list[list[float]] = []
    for ln in lines[1:]:
        words = ln.split()
        if not words or words == names:
            continue
        try:
            row = [float(w) for w in words]
        except ValueError:
            continue                      # a title or message line
        if len(row) == len(names):
            rows.append(row)
    data = np.array(rows, dtype=float).reshape(-1, len(names))
    if series and "step" in names and len(data) > 1:
        step = data[:, names.index("step")]
        keep: list[int] = []
        for k in range(len(step)):
            while keep and step[keep[-1]] > step[k]:
                keep.pop()                # superseded by the resumed run
            if keep and step[keep[-1]] == step[k]:
                continue
            keep.append(k)
        data = data[keep]
    return {n: data[:, i].copy() for i, n in enumerate(names)}


def _run_text(d: Path) -> str:
    p = Path(d) / "run.out"
    return p.read_text(errors="replace") if p.is_file() else ""


def _line(text: str, key: str) -> dict[str, str]:
    """The last line starting with ``key`` as {word: next word}."""
    found = [ln for ln in text.splitlines() if ln.startswith(key)]
    if not found:
        return {}
    w = found[-1].split()
    return {w[i]: w[i + 1] for i in range(1, len(w) - 1)}


def tensile_numbers(d: Path) -> dict[str, Any]:
    from spdem.results import analyse_tensile
    man = json.loads((d / "manifest.json").read_text())
    t = read_table(d / "tensile.txt")
    res = analyse_tensile(t["strain"], t["stress"], broken_bonds=(t["strain"], t["broken"]))
    fail = t["strain"][np.argmax(t["broken"] > 0)] if np.any(t["broken"] > 0) else None
    return dict(result=res, table=t, manifest=man,
                numbers=dict(max_stress=res.max_stress, strain_at_max=res.strain_at_max,
                             yield_offset=None if res.yield_point is None else res.yield_point.stress,
                             end_of_linearity=None if res.linear_limit is None else res.linear_limit.stress,
                             elongation=res.elongation, first_break_strain=None if fail is None else float(fail),
                             broken_final=float(t["broken"][-1]), intact_initial=float(t["intact"][0]),
                             final_stress=float(t["stress"][-1]), n_sub=man["context"]["nspheres"]))


def compression_numbers(d: Path) -> dict[str, Any]:
    from spdem.results import analyse_compression
    man = json.loads((d / "manifest.json").read_text())
    t = read_table(d / "compression.txt")
    res = analyse_compression(t["strain"], t["stress"], broken_bonds=(t["strain"], t["broken"]))
    at40 = float(np.interp(0.4, t["strain"], t["broken"])) if t["strain"][-1] >= 0.4 else None
    n = man["context"]["nspheres"]
    atoms = _line(_run_text(d), "COMPRESSION_DONE")
    return dict(result=res, table=t, manifest=man,
                numbers=dict(plateau=res.plateau, max_stress=res.max_stress, strain_at_max=res.strain_at_max,
                             broken_at_40=at40, broken_per_particle_at_40=None if at40 is None else 2 * at40 / n,
                             strain_final=float(t["strain"][-1]), n_sub=n,
                             intact_initial=float(t["intact"][0]), intact_final=float(atoms.get("intact", "nan"))))


def bed_numbers(d: Path) -> dict[str, Any]:
    man = json.loads((d / "manifest.json").read_text())
    t = read_table(d / "bed.txt")
    text = _run_text(d)
    b = _line(text, "BED ")
    return dict(table=t, manifest=man, numbers=dict(
        porosity=float(b.get("porosity", t["porosity"][-1])), height=float(b.get("height", t["height"][-1])),
        settle_time=float(b.get("time", t["time"][-1])), rms_speed=float(b.get("rms_speed", t["vrms"][-1])),
        at_rest="SETTLED at rest" in text, broken=float(b.get("broken", t["broken"][-1])),
        atoms=int(float(b.get("atoms", t["atoms"][-1]))), n_agg=man["context"]["n_agg"]))


def read_bed_load(d: Path) -> dict[str, np.ndarray]:
    """The loaded phase of a bed_compression run: its table with the time-zero row (the
    deck's LOAD_START line: the bed as the load finds it) put first."""
    t = read_table(Path(d) / "bed_compression.txt")
    start = _line(_run_text(Path(d)), "LOAD_START")
    if start and (not len(t["time_load"]) or t["time_load"][0] > float(start["time_load"])):
        row = {k: float(start[k]) if k in start else (0.0 if k.startswith("plate_force") else np.nan) for k in t}
        t = {k: np.concatenate([[row[k]], v]) for k, v in t.items()}
    return t


def bed_case(d: Path) -> dict[str, Any] | None:
    if not (d / "bed_compression.txt").is_file():
        return None
    man = json.loads((d / "manifest.json").read_text())
    p = man["parameters"]
    t = read_bed_load(d)
    text = _run_text(d)
    ramp = read_table(d / "ramp.txt") if (d / "ramp.txt").is_file() else None
    steady = "STEADY porosity stopped changing" in text
    loaded = t["time_load"] > 0
    force = float(man["context"].get("force", 0.0))
    mean_force = float(np.mean(t["plate_force"][loaded])) if force > 0 and np.any(loaded) else None
    rms = (float(np.sqrt(np.mean(t["plate_force_rms"][loaded] ** 2 + (t["plate_force"][loaded] - mean_force) ** 2)))
           if mean_force is not None and "plate_force_rms" in t else None)
    return dict(temperature=float(p["temperature"]), load=float(p["load"]), dir=str(d), table=t, ramp=ramp,
                steady=steady, initial=float(t["porosity"][0]), final=float(t["porosity"][-1]), time=float(t["time_load"][-1]),
                broken=float(t["broken"][-1]), factor=man["context"]["factor"], done=(d / "done.json").is_file(),
                force=force, mean_force=mean_force, force_rms=rms)


def _fmt(x: Any, unit: str = "", digits: int = 3) -> str:
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "-"
    if unit == "Pa":
        return f"{x:.3g} Pa"
    if unit == "%":
        return f"{100 * x:.2f} %"
    return f"{x:.{digits}g}{(' ' + unit) if unit else ''}"


def _pictures(work: Path, out: Path, cases: list[dict], notes: list[str]) -> list[tuple[str, Path]]:
    pics: list[tuple[str, Path]] = []
    try:
        from spdem.render import offscreen_available
        ok, why = offscreen_available()
        if not ok:
            notes.append(f"pictures skipped: no off-screen rendering ({why})")
            return pics
        from spdem.dump import read_dump
        from spdem.render import pick_central_agglomerate, render_agglomerate_series, render_frame, render_panels
        from spdem.render_style import RenderStyle, fit_style
    except Exception as exc:  # noqa: BLE001
        notes.append(f"pictures skipped: {type(exc).__name__}: {exc}")
        return pics
    pdir = out / "pictures"
    pdir.mkdir(parents=True, exist_ok=True)
    # specimens coloured by broken bonds
    for scene, cap in (("tensile", "Tensile specimen at strains {s} (Figure 4), coloured by broken bonds"),
                       ("compression", "Compressed agglomerate at strains {s} (Figure 6), coloured by broken bonds")):
        files = sorted((work / scene).glob(f"dump.{scene}_e*"))
        if not files:
            continue
        frames = [read_dump(f)[-1] for f in files]
        labels = [f.name.split("_e")[-1] for f in files]
        try:
            style = fit_style(frames, RenderStyle(color_by="f_brokenBonds", view="front"))
            p = render_panels(frames, pdir / f"{scene}_frames.png", labels=[f"strain {x}" for x in labels], style=style)
            pics.append((cap.format(s=", ".join(labels)), p))
        except Exception as exc:  # noqa: BLE001
            notes.append(f"{scene} pictures failed: {type(exc).__name__}: {exc}")
    # settled bed and final beds coloured by agglomerate
    bed_dump = work / "bed_generation" / "bed.dump"
    finals = [(c, c["dir"]) for c in cases if (Path(c["dir"]) / "final.dump").is_file()]
    try:
        if bed_dump.is_file():
            fr = read_dump(bed_dump)[-1]
            pics.append(("Settled bed, coloured by agglomerate (Figure 1, right)",
                         render_frame(fr, pdir / "bed_settled.png", RenderStyle(color_by="f_agglomerateID"))))
        for temp in sorted({c["temperature"] for c, _ in finals}):
            sel = sorted([(c, d) for c, d in finals if c["temperature"] == temp], key=lambda x: x[0]["load"])
            frames = ([read_dump(bed_dump)[-1]] if bed_dump.is_file() else []) + [read_dump(Path(d) / "final.dump")[-1] for _, d in sel]
            labels = (["settled"] if bed_dump.is_file() else []) + [f"{c['load']:g} kPa" for c, _ in sel]
            style = fit_style(frames, RenderStyle(color_by="f_agglomerateID"))
            pics.append((f"Final beds at {temp:g} C: {', '.join(labels)} (Figure 9)",
                         render_panels(frames, pdir / f"bed_final_{temp:g}C.png", labels=labels, style=style)))
            aid = pick_central_agglomerate(frames[0])
            pics.append((f"One agglomerate near the middle of the bed at {temp:g} C across loads (Figure 10)",
                         render_agglomerate_series(frames, aid, pdir / f"agglomerate_{temp:g}C.png", labels=labels)))
    except Exception as exc:  # noqa: BLE001
        notes.append(f"bed pictures failed: {type(exc).__name__}: {exc}")
    return pics


def postprocess(work: Path, out: Path, effects: dict | None = None) -> dict[str, Any]:
    work, out = Path(work), Path(out)
    out.mkdir(parents=True, exist_ok=True)
    notes: list[str] = []
    summary: dict[str, Any] = {}
    # agglomerates
    aggs = {}
    for d in sorted((work / "agglomerates").glob("*")):
        f = d / "agglomerate.json"
        if f.is_file():
            aggs[d.name] = json.loads(f.read_text())
    summary["agglomerates"] = aggs
    tens = comp = bed = None
    if (work / "tensile" / "tensile.txt").is_file():
        tens = tensile_numbers(work / "tensile")
        summary["tensile"] = tens["numbers"]
    if (work / "compression" / "compression.txt").is_file():
        comp = compression_numbers(work / "compression")
        summary["compression"] = comp["numbers"]
    if (work / "bed_generation" / "bed.txt").is_file():
        bed = bed_numbers(work / "bed_generation")
        summary["bed"] = bed["numbers"]
    cases = []
    for d in sorted((work / "bed_compression").glob("*")):
        c = bed_case(d)
        if c:
            cases.append(c)
    summary["bed_compression"] = [{k: v for k, v in c.items() if k not in ("table", "ramp")} for c in cases]
    if effects:
        summary["effects"] = {k: effects[k] for k in ("scene", "ratio_loop_time", "ratio_wall_time", "repeats", "note") if k in effects}
    timing = out / "timing.json"
    # plots and report through spdem
    from spdem.porosity import PorosityCase
    from spdem.report import build_report
    bed_cases = [PorosityCase(c["temperature"], c["load"], c["table"]["time_load"], c["table"]["porosity"]) for c in cases
                 if len(c["table"]["time_load"]) >= 2]
    pictures = _pictures(work, out, cases, notes)
    window = None
    if cases:
        window = max(json.loads((Path(c["dir"]) / "manifest.json").read_text())["parameters"]["steady_window"] for c in cases)
    tol = max((json.loads((Path(c["dir"]) / "manifest.json").read_text())["parameters"]["steady_tol"] for c in cases), default=1e-3)
    report = build_report(out / "report", tensile=tens["result"] if tens else None,
                          compression=comp["result"] if comp else None, bed_cases=bed_cases,
                          steady_window=window, steady_tol=tol, pictures=[(c, p) for c, p in pictures],
                          sources=[str(work)], title="Sub-particle DEM demo (reduced scale): results against the paper")
    summary["report"] = str(report)
    summary["pictures"] = [str(p) for _, p in pictures]
    summary["notes"] = notes
    (out / "summary.json").write_text(json.dumps(summary, indent=1, default=str) + "\n")
    (out / "summary.md").write_text(summary_markdown(summary, timing))
    return summary


def summary_markdown(s: dict[str, Any], timing_file: Path | None = None) -> str:
    L = ["# Demo results (reduced scale) beside the paper", ""]
    L += ["| test | quantity | simulated | paper |", "|---|---|---|---|"]
    for name, a in s.get("agglomerates", {}).items():
        paper_z = PAPER.tensile_coordination if name.startswith("cylinder") else PAPER.compression_coordination
        L.append(f"| agglomerate {name} | sub-particles | {a['n']} | {5250 if name.startswith('cylinder') else (1268 if '7.5' in name else 500)} (paper scale) |")
        L.append(f"| agglomerate {name} | packing fraction (mean support radius) | {a['packing_fraction']:.3f} | 0.5 |")
        L.append(f"| agglomerate {name} | core packing fraction | {a['core_packing_fraction']:.3f} | - |")
        L.append(f"| agglomerate {name} | mean coordination (f_intactBonds) | {a['coordination']:.2f} | {paper_z} |")
    t = s.get("tensile")
    if t:
        L += [f"| tensile | maximum stress | {_fmt(t['max_stress'], 'Pa')} | {PAPER.tensile_max_stress:.3g} Pa |",
              f"| tensile | strain at maximum | {_fmt(t['strain_at_max'], '%')} | {100 * PAPER.tensile_strain_at_max:.1f} % |",
              f"| tensile | yield (0.2 % offset) | {_fmt(t['yield_offset'], 'Pa')} | {PAPER.tensile_yield_stress:.3g} Pa |",
              f"| tensile | elongation at failure (stress < 10 % of max) | {_fmt(t['elongation'], '%')} | {100 * PAPER.tensile_elongation:.0f} % |",
              f"| tensile | broken bonds at the end / bonds at start | {t['broken_final']:g} / {t['intact_initial']:g} | progressive |"]
    c = s.get("compression")
    if c:
        L += [f"| compression | plateau stress (strain 0.2-0.4) | {_fmt(c['plateau'], 'Pa')} | {PAPER.compression_plateau_stress:.3g} Pa |",
              f"| compression | maximum stress | {_fmt(c['max_stress'], 'Pa')} | - |",
              f"| compression | broken bonds per sub-particle at 40 % | {_fmt(c['broken_per_particle_at_40'])} | few |"]
    b = s.get("bed")
    if b:
        L += [f"| bed | initial porosity (eq. 6, mean of column tops) | {b['porosity']:.3f} | {PAPER.bed_initial_porosity} |",
              f"| bed | settling time / at rest | {b['settle_time']:.3f} s / {b['at_rest']} | until at rest |",
              f"| bed | agglomerates x sub-particles | {b['n_agg']} x {b['atoms'] // max(1, b['n_agg'])} | 136 x 500 |"]
    L += ["", "## Bed compression (final porosity, eq. 6)", "",
          "| T (C) | factor | load (kPa) | porosity before load | final porosity | steady | time under load (s) | broken bonds |",
          "|---|---|---|---|---|---|---|---|"]
    for cs in sorted(s.get("bed_compression", []), key=lambda x: (x["temperature"], x["load"])):
        L.append(f"| {cs['temperature']:g} | {cs['factor']:g} | {cs['load']:g} | {cs['initial']:.3f} | {cs['final']:.3f} | "
                 f"{'yes' if cs['steady'] else 'no'} | {cs['time']:.3f} | {cs['broken']:g} |")
    L += ["", "Paper: final porosity falls with load and temperature (Figure 11, trends only; no table in the text).", ""]
    e = s.get("effects")
    if e:
        L += ["## Effects", "",
              f"'Everything on' {e['scene']} deck (gravity, box walls, dumps and thermo every 100 steps) against the scene's own deck, "
              f"measured alternately in the same run: loop-time ratio {e['ratio_loop_time']:.2f}, wall-time ratio {e['ratio_wall_time']:.2f}.", ""]
    if timing_file and Path(timing_file).is_file():
        tm = json.loads(Path(timing_file).read_text())
        L += ["## Timing (s)", "", "| stage | wall time |", "|---|---|"]
        for k, v in tm.get("timing", {}).items():
            L.append(f"| {k} | {v} |")
        L.append("")
    if s.get("notes"):
        L += ["## Notes", ""] + [f"- {n}" for n in s["notes"]] + [""]
    L += [f"Report with plots: `{s.get('report', '')}`", ""]
    return "\n".join(L)
