"""The demo's table: one column per specimen set (reduced, reduced with creep, paper), each
number marked met or missed against the target and fitted or predicted by its set."""

from __future__ import annotations

from pathlib import Path

from spdem.outputs.summary import summary_markdown
from spdem.targets import TARGETS


def _targets() -> list[dict]:
    return [dict(name=t.name, paper=t.paper, tolerance=t.tolerance, kind=t.kind, what=t.what) for t in TARGETS]


def test_each_set_has_its_column_and_its_marks() -> None:
    fitted = {"name": "reduced5_visco", "fitted_to": ["tensile_max"]}
    s = {
        "targets": _targets(),
        "scales": {
            "reduced": {"set": {"name": "reduced5", "fitted_to": []}, "numbers": {"tensile_max": 3.6e5}},
            "reduced_creep": {"set": fitted, "numbers": {"tensile_max": 5.0e5}},
            "paper": {"set": {"name": "paper"}, "numbers": {}},
        },
    }
    md = summary_markdown(s)
    head = next(line for line in md.splitlines() if line.startswith("| quantity"))
    assert head.split(" | ")[3:] == [
        "reduced scale (set reduced5)",
        "reduced scale, bonds creep (set reduced5_visco)",
        "paper scale (set paper) |",
    ]
    row = next(line for line in md.splitlines() if line.startswith("| maximum tensile stress")).split(" | ")
    assert row[3] == "3.60e+05 Pa: missed, predicted"  # -27 % against 4.9e5 +- 10 %
    assert row[4] == "5.00e+05 Pa: met, fitted"
    assert row[5] == "- |"
    s["bed"] = {
        "porosity": 0.404,
        "set": {"name": "reduced5", "fitted_to": ["bed_initial_porosity (through the envelope offset)"]},
        "n_agg": 136,
        "atoms": 8568,
        "settle_time": 0.065,
        "at_rest": True,
    }
    bed = next(line for line in summary_markdown(s).splitlines() if line.startswith("| bed initial porosity")).split(
        " | "
    )
    assert bed[3:] == [
        "0.404: met, fitted",
        "- (the bed is made of the first column's set)",
        "- (docs/reproduction.md, Figure 1: the paper-scale bed) |",
    ]


def test_every_column_gets_a_curve_on_one_plot(tmp_path: Path) -> None:
    from spdem.outputs.report_folder import _specimen_plots

    head = "step strain stress broken atoms\n"
    dirs = {}
    for k, scale in enumerate(("reduced", "reduced_creep", "paper")):
        d = tmp_path / scale / "tensile"
        d.mkdir(parents=True)
        (d / "tensile.txt").write_text(
            head + "".join(f"{i} {0.001 * i} {1e4 * (k + 1) * i} {i // 3} 656\n" for i in range(1, 20))
        )
        dirs[scale] = tmp_path / scale
    scales = {k: {"set": {"name": f"set{k}"}} for k in dirs}
    made = _specimen_plots(dirs, scales, tmp_path / "out")
    assert made == [str(tmp_path / "out" / "specimens_tensile.png")] and Path(made[0]).stat().st_size > 1000
    assert _specimen_plots({"reduced": dirs["reduced"]}, scales, tmp_path / "one") == []  # one column: no plot
