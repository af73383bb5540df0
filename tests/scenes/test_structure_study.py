"""The structure study (spdem.studies.structure) at 5 per radius: each recipe's templates are the
ones the specimens ran (their bond gap in the decks), the numbers are recorded with the templates'
measures, the table is written, and a second call re-uses every finished point (no new run)."""

from __future__ import annotations

from pathlib import Path

import pytest

from spdem.scenes.spheres import read_spheres
from spdem.studies.structure import run_study
from spdem.studies.structure_report import write_structure_report

pytestmark = pytest.mark.slow


def test_a_small_study_runs_records_and_resumes(liggghts: Path, tmp_path: Path) -> None:
    values = {"scale": "reduced", "strain_max": 0.04}
    out = tmp_path / "study"
    points = run_study(out, ["gas", "packed"], [1], values, jobs=2, log=lambda _m: None)
    assert [(p["recipe"], p["seed"]) for p in points] == [("gas", 1), ("packed", 1)]
    for p in points:
        cyl = p["templates"]["cylinder_R5_5mm"]
        deck = (out / f"{p['recipe']}_s1" / "specimens" / "tensile" / "in.tensile").read_text()
        gap = read_spheres(cyl["template"]).header["bond_gap"]
        assert f"bondGap {gap:g}" in deck or f"bondGap {gap}" in deck, (gap, p["recipe"])
        assert p["numbers"]["tensile_max"] > 0 and p["numbers"]["compression_plateau"] > 0
        assert 0.49 <= cyl["nominal_packing_fraction"] <= 0.51
    assert points[0]["templates"]["cylinder_R5_5mm"]["coordination"] == pytest.approx(5.26, abs=0.1)
    stamps = {f: f.stat().st_mtime_ns for f in out.glob("*/specimens/*/done.json")}
    again = run_study(out, ["gas", "packed"], [1], values, jobs=1, log=lambda _m: None)
    assert [p["numbers"] for p in again] == [p["numbers"] for p in points]
    assert {f: f.stat().st_mtime_ns for f in out.glob("*/specimens/*/done.json")} == stamps
    table = write_structure_report(out).read_text()
    assert "| gas (1) |" in table and "| packed (1) |" in table and "| paper |" in table
    assert (out / "structure_profiles.png").is_file() and (out / "structure_tensile.png").is_file()
