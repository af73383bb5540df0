"""Markdown report: the simulated numbers beside the paper's, with plots and pictures.

:func:`build_report` takes explicit, already analysed results (no file conventions):
it draws the plots into the output folder, fills the numbers table (each value beside
the paper's, from :mod:`spdem.targets`) and writes ``report.md`` from the Jinja2
template ``templates/report.md.j2``. Pictures made elsewhere (e.g. by
:mod:`spdem.outputs.pictures`) are listed with their captions. :mod:`spdem.measurements.results_folder` reads
a results folder laid out by convention and calls this.
"""

from __future__ import annotations

import datetime as _dt
import os
import re
from collections.abc import Sequence
from importlib import metadata
from os import PathLike
from pathlib import Path

import jinja2

from spdem.measurements.porosity import PorosityCase, PorosityRow, porosity_vs_load
from spdem.measurements.results import CompressionResult, TensileResult, comparison_rows
from spdem.outputs.formats import format_value
from spdem.outputs.plots import (
    plot_broken_bonds,
    plot_final_porosity_vs_load,
    plot_porosity_vs_time,
    plot_stress_strain,
)
from spdem.targets import PAPER, PaperTargets

__all__ = ["build_report", "format_value"]

StrPath = str | PathLike[str]
_TEMPLATE_DIR = Path(__file__).with_name("templates")


def _ratio(value: float | None) -> str:
    return "n/a" if value is None else f"{value:.2f}"


def _environment() -> jinja2.Environment:
    env = jinja2.Environment(
        loader=jinja2.FileSystemLoader(str(_TEMPLATE_DIR)),
        undefined=jinja2.StrictUndefined,
        keep_trailing_newline=True,
        autoescape=False,
    )
    env.filters["num"] = format_value
    env.filters["ratio"] = _ratio
    return env


def _version() -> str:
    try:
        return metadata.version("spdem")
    except metadata.PackageNotFoundError:
        return "unknown"


def _rel(path: Path, base: Path) -> str:
    try:
        return Path(os.path.relpath(path.resolve(), base.resolve())).as_posix()
    except ValueError:
        return path.resolve().as_posix()


def build_report(
    out_dir: StrPath,
    tensile: TensileResult | None = None,
    compression: CompressionResult | None = None,
    bed_cases: Sequence[PorosityCase] = (),
    steady_window: float | None = None,
    steady_tol: float = 1e-3,
    pictures: Sequence[tuple[str, StrPath]] = (),
    sources: Sequence[StrPath] = (),
    title: str = "Sub-particle DEM: results against the paper",
    paper: PaperTargets = PAPER,
    gas_rows: Sequence[dict] = (),
    gas_plots: Sequence[tuple[str, StrPath]] = (),
) -> Path:
    """Write ``OUT/report.md`` (and its plots in ``OUT/plots/``); returns the report path.

    Parameters
    ----------
    tensile, compression:
        Analysed curves (:func:`spdem.measurements.results.analyse_tensile`, ``analyse_compression``).
    bed_cases:
        Porosity-against-time runs; they give Figure 8 (one plot per temperature), the
        Figure 11 table and plot, and the initial porosity.
    steady_window, steady_tol:
        Steady-state window (s; default 10 % of the longest run) and absolute tolerance in
        porosity, for the final porosity (:func:`spdem.measurements.porosity.porosity_vs_load`).
    pictures:
        (caption, PNG path) pairs to show.
    sources:
        Input files to list at the end.
    gas_rows, gas_plots:
        The gas's pressure drop of each loaded run (``temperature``, ``load``, ``porosity``,
        ``ergun``, ``kozeny_carman`` in Pa/m) and its plots (spdem.outputs.report_folder.pressure_drops).
    """
    out = Path(out_dir)
    plot_dir = out / "plots"
    out.mkdir(parents=True, exist_ok=True)
    plots: list[tuple[str, Path]] = []
    if tensile is not None:
        plots.append(
            (
                "Tensile stress against strain (Figure 3a); dashed and starred: the paper",
                plot_stress_strain(
                    tensile.strain,
                    tensile.stress,
                    plot_dir / "tensile_stress_strain.png",
                    "tensile",
                    tensile.linear_limit,
                    paper,
                ),
            )
        )
        if tensile.broken_bonds is not None:
            plots.append(
                (
                    "Tensile test: broken bonds against strain (Figure 3b)",
                    plot_broken_bonds(
                        *tensile.broken_bonds, plot_dir / "tensile_broken_bonds.png", "Tensile test: broken bonds"
                    ),
                )
            )
    if compression is not None:
        plots.append(
            (
                "Compressive stress against strain (Figure 5a); dashed: the paper's plateau",
                plot_stress_strain(
                    compression.strain,
                    compression.stress,
                    plot_dir / "compression_stress_strain.png",
                    "compression",
                    None,
                    paper,
                ),
            )
        )
        if compression.broken_bonds is not None:
            plots.append(
                (
                    "Compression: broken bonds against strain (Figure 5b)",
                    plot_broken_bonds(
                        *compression.broken_bonds,
                        plot_dir / "compression_broken_bonds.png",
                        "Compression: broken bonds",
                    ),
                )
            )
    table: dict[float, list[PorosityRow]] = {}
    if bed_cases:
        window = steady_window
        if window is None:
            window = 0.1 * max(float(c.time[-1] - c.time[0]) for c in bed_cases) or 1.0
        steady_window = window
        table = porosity_vs_load(bed_cases, window, steady_tol)
        for temp in sorted({c.temperature for c in bed_cases}):
            series = {
                f"{c.load:g} kPa": (c.time, c.porosity)
                for c in sorted(bed_cases, key=lambda c: c.load)
                if c.temperature == temp
            }
            plots.append(
                (
                    f"Porosity against time at {temp:g} C (Figure 8)",
                    plot_porosity_vs_time(
                        series, plot_dir / f"porosity_vs_time_{temp:g}C.png", paper, f"Bed porosity at {temp:g} C"
                    ),
                )
            )
        plots.append(
            (
                "Final porosity against load (Figure 11)",
                plot_final_porosity_vs_load(table, plot_dir / "final_porosity_vs_load.png", paper),
            )
        )
    plots.extend((c, Path(p)) for c, p in gas_plots)
    text = (
        _environment()
        .get_template("report.md.j2")
        .render(
            title=title,
            version=_version(),
            date=_dt.date.today().isoformat(),
            rows=comparison_rows(tensile, compression, bed_cases, paper),
            porosity_table=table,
            steady_window=f"{steady_window:g} s" if steady_window is not None else "",
            steady_tol=f"{steady_tol:g}",
            plots=[(c, _rel(p, out)) for c, p in plots],
            pictures=[(c, _rel(Path(p), out)) for c, p in pictures],
            sources=[str(s) for s in sources],
            gas_rows=list(gas_rows),
        )
    )
    report = out / "report.md"
    report.write_text(re.sub(r"\n{3,}", "\n\n", text))
    return report
