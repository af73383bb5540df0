"""The summary of a report of scene runs: every target's number beside the paper's, marked met
or missed and fitted or predicted by the parameter set that made it (summary.md), the
specimens' other numbers, the bed and the loaded bed, the stages' timing.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

from spdem.outputs.formats import format_value
from spdem.targets import ACCEPTANCE, BED_COMPRESSION_KEYS, FITTED_KEYS, PAPER, Target, fitted_keys

SCALE_LABELS = {"reduced": "reduced scale", "reduced_creep": "reduced scale, bonds creep", "paper": "paper scale"}


def _fmt(x: Any, unit: str = "", digits: int = 3) -> str:
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "-"
    if unit == "Pa":
        return format_value(x, "Pa")
    if unit == "%":
        return f"{100 * x:.2f} %"
    return f"{x:.{digits}g}{(' ' + unit) if unit else ''}"


def _keys(rec: dict) -> frozenset[str] | None:
    """The keys the set record's ``fitted_to`` names; None when an entry names none (a record
    written before the keys: fitted or predicted cannot be told)."""
    try:
        return fitted_keys(list(rec.get("fitted_to", [])))
    except ValueError:
        return None


def _fitted(rec: dict | None, name: str) -> str:
    """``fitted`` when the set that made the number names ``name`` in its ``fitted_to``
    (spdem.targets.fitted_keys: the key exactly), else ``predicted``."""
    if not rec:
        return "no set"
    keys = _keys(rec)
    if keys is None:
        return "fitted_to unreadable"
    return "fitted" if name in keys else "predicted"


def bed_compression_heading(runs: list[dict]) -> str:
    """The heading of the loaded bed's table, from the sets of its runs (each run's ``set``
    record): which set was fitted to the loaded bed (BED_COMPRESSION_KEYS), else that nothing
    here was fitted."""
    fitted: dict[str, list[str]] = {}
    unknown: set[str] = set()
    for run in runs:
        rec = run.get("set")
        if not rec:
            unknown.add("no set")
            continue
        keys = _keys(rec)
        if keys is None:
            unknown.add(f"set {rec.get('name', '-')}: fitted_to unreadable")
        elif keys & set(BED_COMPRESSION_KEYS):
            fitted[rec.get("name", "-")] = sorted(keys & set(BED_COMPRESSION_KEYS))
    if fitted:
        what = "; ".join(
            f"set {n} to {', '.join(f'{k} ({FITTED_KEYS[k]})' for k in ks)}" for n, ks in sorted(fitted.items())
        )
        head = f"fitted: {what}; the runs of that set are not predictions"
    elif unknown:
        head = f"fitted or predicted not known for every run ({', '.join(sorted(unknown))})"
    else:
        head = "nothing here was fitted: every number is predicted"
    return f"## Bed compression ({head})"


def _met(value: float | None, target: dict) -> str:
    t = Target(target["name"], target["paper"], target["tolerance"], target["kind"], target["what"])
    if value is None:
        return "-"
    return "met" if abs(t.error(value)) <= 1.0 else "missed"


def _value(name: str, x: float | None) -> str:
    if x is None:
        return "-"
    if "strain" in name or "elongation" in name:
        return f"{100 * x:.2f} %"
    if "whole" in name:
        return f"{100 * x:.0f} %"
    return format_value(x, "Pa")


def _tolerance(t: dict) -> str:
    if t["kind"] == "relative":
        return f"+-{100 * t['tolerance']:.0f} %"
    if t["kind"] == "absolute":
        return f"+-{100 * t['tolerance']:.1f} points"
    return f">= {100 * t['paper']:.0f} %"


def summary_markdown(s: dict[str, Any], timing_file: Path | None = None) -> str:
    scales = s.get("scales", {})
    L = [
        f"# {s.get('title') or 'Demo results beside the paper'}",
        "",
        "Each number comes from the run it names, made with the parameter set it names; **fitted** means that set was fitted "
        "to that very number (its `fitted_to` list), **predicted** that it was not. Targets: the project's tolerances "
        "(`spdem.targets.ACCEPTANCE`).",
        "",
    ]
    head = ["quantity", "paper", "target"]
    for scale, e in scales.items():
        rec = e.get("set") or {}
        head.append(f"{SCALE_LABELS.get(scale, scale)} (set {rec.get('name', '-')})")
    L += ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for t in s.get("targets", []):
        row = [t["what"].split(":")[0], _value(t["name"], t["paper"]), _tolerance(t)]
        for _scale, e in scales.items():
            v = e.get("numbers", {}).get(t["name"])
            row.append(
                f"{_value(t['name'], v)}: {_met(v, t)}, {_fitted(e.get('set'), t['name'])}" if v is not None else "-"
            )
        L.append("| " + " | ".join(row) + " |")
    b = s.get("bed")
    if b:
        tol = ACCEPTANCE["bed_initial_porosity"]
        ok = "met" if abs(b["porosity"] - PAPER.bed_initial_porosity) <= tol else "missed"
        row = [
            "bed initial porosity (eq. 6, H_bed where a plate laid on the bed rests)",
            f"{PAPER.bed_initial_porosity}",
            f"+-{tol}",
            f"{b['porosity']:.3f}: {ok}, {_fitted(b.get('set'), 'bed_initial_porosity')}",
        ]
        row += [
            "- (docs/reproduction.md, Figure 1: the paper-scale bed)"
            if scale == "paper"
            else "- (the bed is made of the first column's set)"
            for scale in list(scales)[1:]
        ]
        L.append("| " + " | ".join(row) + " |")
    for scale, e in scales.items():
        c = e.get("compression")
        if c:
            L.append(
                f"\n{SCALE_LABELS.get(scale, scale)} compression: bonds lost per sub-particle at 40 % (a broken bond counted at both its sub-particles) {_fmt(c['broken_per_particle_at_40'])} "
                f"(paper: few), maximum {_fmt(c['max_stress'], 'Pa')} at {_fmt(c['strain_at_max'], '%')}."
            )
    if b:
        L += [
            "",
            f"Bed: {b['n_agg']} agglomerates x {b['atoms'] // max(1, b['n_agg'])} sub-particles, at rest after "
            f"{b['settle_time']:.3f} s ({'at rest' if b['at_rest'] else 'NOT at rest'}); porosity with the mean of the "
            f"column tops as the surface {b.get('porosity_surface', float('nan')):.3f}"
            + (
                f"; {b['contacts']:.2f} sub-particles per agglomerate touch another agglomerate"
                if b.get("contacts")
                else ""
            )
            + ".",
        ]
    L += [
        "",
        bed_compression_heading(s.get("bed_compression", [])),
        "",
        "| T (C) | factor | load (kPa) | porosity at contact | final porosity | steady | time under load (s) | "
        "mean plate force / load | rms fluctuation / load | broken bonds | contact sub-particles per agglomerate |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for cs in sorted(s.get("bed_compression", []), key=lambda x: (x["temperature"], x["load"])):
        mf = "-" if not cs.get("mean_force") else f"{cs['mean_force'] / cs['force']:.4f}"
        rf = "-" if not cs.get("force_rms") else f"{cs['force_rms'] / cs['force']:.2f}"
        L.append(
            f"| {cs['temperature']:g} | {cs['factor']:g} | {cs['load']:g} | {cs['initial']:.3f} | {cs['final']:.3f} | "
            f"{'yes' if cs['steady'] else 'no'} | {cs['time']:.3f} | {mf} | {rf} | {cs['broken']:g} | "
            f"{_fmt(cs.get('contacts'))} |"
        )
    L += [
        "",
        "Paper: final porosity falls with load and temperature (Figure 11, trends only; no table in the text).",
        "",
    ]
    if timing_file and Path(timing_file).is_file():
        tm = json.loads(Path(timing_file).read_text())
        L += ["## Timing (s)", "", "| stage | wall time |", "|---|---|"]
        for k, v in tm.get("timing", {}).items():
            L.append(f"| {k} | {v} |")
        L.append("")
    if s.get("notes"):
        L += ["## Notes", ""] + [f"- {n}" for n in s["notes"]] + [""]
    if s.get("specimen_plots"):
        L += ["Every column's specimen curves: " + ", ".join(f"`{x}`" for x in s["specimen_plots"]), ""]
    L += [f"Report with plots: `{s.get('report', '')}`", ""]
    return "\n".join(L)
