"""Fitted or predicted comes from the sets (issue 26, item 6): each set's ``fitted_to`` names
keys of spdem.targets.FITTED_KEYS, the report marks a number fitted when the set that made it
names its key exactly, the loaded bed's heading is computed from its runs' sets, a set on
another's templates carries that set's fit to the bed's porosity, and the Makefile and the
README take the envelope from the set instead of writing its number."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from spdem.checkout import ROOT, SETS_DIR
from spdem.outputs.summary import _fitted, bed_compression_heading, summary_markdown
from spdem.scenes.errors import SceneError
from spdem.scenes.sets import load_set, write_set
from spdem.targets import FITTED_KEYS, TARGETS, fitted_keys

SHIPPED = sorted(p.stem for p in SETS_DIR.glob("*.toml"))


def _record(name: str) -> dict:
    return load_set(name).record()


def test_a_key_is_read_exactly_and_anything_else_is_refused() -> None:
    assert fitted_keys(["tensile_max", "bed_creep (tau0 only)"]) == {"tensile_max", "bed_creep"}
    assert fitted_keys([]) == frozenset()
    for bad in (
        "tensile",
        "tensile_maximum",
        "tensile_max, the maximum",
        "tensile_max(tau0)",
        "bed creep linear in time (n, tau at 35 C)",
        "Tensile_max",
    ):
        with pytest.raises(ValueError, match="fitted_to entry"):
            fitted_keys([bad])
    assert {t.name for t in TARGETS} | {"bed_initial_porosity", "bed_creep"} == set(FITTED_KEYS)


def test_a_set_naming_no_key_is_refused(tmp_path: Path) -> None:
    p = write_set(tmp_path / "s.toml", {"name": "s", "fitted_to": ["tensile max (by hand)"]}, {"scale": "reduced"}, {})
    with pytest.raises(SceneError, match="fitted_to entry 'tensile max"):
        load_set(str(p))


@pytest.mark.parametrize("name", SHIPPED)
def test_every_shipped_set_names_keys(name: str) -> None:
    fitted_keys(load_set(name).meta.get("fitted_to", []))


def test_a_set_on_the_templates_of_a_set_fitted_to_the_bed_was_fitted_to_it_too() -> None:
    """The chain: a bed's porosity is fixed by its templates' envelope; a set whose templates
    are those of a set fitted to the porosity lists it too (reduced5_visco, _ductile, _creep
    on reduced5's), one on unfitted templates does not (table1's)."""
    sets = {n: load_set(n) for n in SHIPPED}
    fitted = [ps for ps in sets.values() if "bed_initial_porosity" in fitted_keys(ps.meta.get("fitted_to", []))]
    fitted_structure = {Path(t) for ps in fitted for t in ps.templates.values()}
    for n, ps in sets.items():
        on_fitted = any(Path(t) in fitted_structure for t in ps.templates.values())
        assert ("bed_initial_porosity" in fitted_keys(ps.meta.get("fitted_to", []))) == on_fitted, n
    assert "bed_initial_porosity" in fitted_keys(sets["reduced5_visco"].meta["fitted_to"])
    assert "bed_initial_porosity" not in fitted_keys(sets["table1_creep"].meta["fitted_to"])


def test_the_labels_of_the_shipped_sets() -> None:
    """The mislabels of issue 26: reduced5_creep's tensile maximum is fitted (tau0 and q were
    chosen for it), its elongation predicted; reduced5_visco's bed porosity is fitted (reduced5's
    envelope); table1's numbers are predicted."""
    creep, visco, table1 = _record("reduced5_creep"), _record("reduced5_visco"), _record("table1")
    assert _fitted(creep, "tensile_max") == "fitted"
    assert _fitted(creep, "tensile_elongation") == "predicted"
    assert _fitted(creep, "compression_plateau") == "predicted"
    assert _fitted(visco, "bed_initial_porosity") == "fitted"
    assert _fitted(table1, "bed_initial_porosity") == "predicted" and _fitted(table1, "tensile_max") == "predicted"
    assert _fitted(None, "tensile_max") == "no set"
    # a record of a run made before the keys: not guessed from the words
    assert _fitted({"name": "old", "fitted_to": ["tensile max by hand"]}, "tensile_max") == "fitted_to unreadable"


def _run(set_name: str | None, load: float = 0.5) -> dict:
    return {
        "temperature": 35.0,
        "factor": 0.12,
        "load": load,
        "initial": 0.40,
        "final": 0.38,
        "steady": True,
        "time": 0.1,
        "broken": 0.0,
        "force": 1.0,
        "mean_force": 1.0,
        "force_rms": 0.1,
        "set": _record(set_name) if set_name else None,
    }


def test_the_loaded_beds_heading_is_read_from_its_runs_sets() -> None:
    assert (
        bed_compression_heading([_run("reduced5"), _run("reduced5", 2.8)])
        == "## Bed compression (nothing here was fitted: every number is predicted)"
    )
    for name in ("reduced5_creep", "table1_creep"):
        head = bed_compression_heading([_run("reduced5"), _run(name, 2.8)])
        assert head.startswith(f"## Bed compression (fitted: set {name} to bed_creep") and "nothing" not in head
    assert "not known" in bed_compression_heading([_run(None)])
    assert bed_compression_heading([]).endswith("(nothing here was fitted: every number is predicted)")


def test_the_summary_heading_follows_the_runs() -> None:
    targets = [dict(name=t.name, paper=t.paper, tolerance=t.tolerance, kind=t.kind, what=t.what) for t in TARGETS]
    s = {"targets": targets, "scales": {}, "bed_compression": [_run("reduced5_creep")]}
    md = summary_markdown(s)
    assert "## Bed compression (fitted: set reduced5_creep" in md and "nothing here was fitted" not in md
    s["bed_compression"] = [_run("reduced5")]
    assert "## Bed compression (nothing here was fitted: every number is predicted)" in summary_markdown(s)


def test_the_makefile_and_readme_take_the_envelope_from_the_set() -> None:
    """No shipped set's envelope offset is written as a number on a calibrate command line."""
    envelopes = {n: float(load_set(n).meta["envelope"]) for n in SHIPPED if load_set(n).meta.get("envelope")}
    assert envelopes["reduced5"] == 0.0688
    for f in ("Makefile", "README.md", "docs/scenes.md"):
        text = (ROOT / f).read_text()
        for line in (ln for ln in text.splitlines() if "calibrate" in ln):
            given = [float(x) for x in re.findall(r"--envelope[ =](-?[0-9.]+)", line)]
            assert not set(given) & set(envelopes.values()), f"{f}: {line}"
        assert "--envelope-of reduced5" in text or "calibrate" not in text, f


def test_calibrate_takes_the_envelope_and_its_fit_from_the_set(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """``calibrate --envelope-of reduced5``: reduced5's offset, no bed stage, and the new set
    lists the bed's porosity as fitted through reduced5 (the specimens and the templates
    stubbed: no run)."""
    pytest.importorskip("optuna")
    import spdem.studies.calibrate as cal

    def templates(scale: str, spr: float, install: bool, out: Path, envelope: float) -> dict:
        out.mkdir(parents=True, exist_ok=True)
        (out / "sphere_R5.5mm.txt").write_text(f"# envelope {envelope}\n")
        return {"sphere": {"shape": "sphere", "nominal_radius": 5.5e-3, "template": str(out / "sphere_R5.5mm.txt")}}

    monkeypatch.setattr(cal, "measure_specimens", lambda *a, **k: {t.name: t.paper for t in TARGETS})
    monkeypatch.setattr(cal, "make_smooth_templates", templates)
    sets = tmp_path / "sets"
    cal.calibrate("chained", 5, 1, tmp_path / "study", jobs=1, sets_dir=sets, progress=False, envelope_of="reduced5")
    ps = load_set(str(sets / "chained.toml"))
    assert ps.meta["envelope"] == 0.0688 and "--envelope-of reduced5" in ps.meta["made_by"]
    assert "bed_initial_porosity" in fitted_keys(ps.meta["fitted_to"])
    assert "reduced5's envelope offset 0.0688" in (sets / "chained.toml").read_text()
    # the same offset from a set not fitted to the bed: the new set is not either
    plain = write_set(
        tmp_path / "plain.toml",
        {"name": "plain", "fitted_to": ["tensile_max"], "envelope": 0.0688},
        {"scale": "reduced"},
        {},
    )
    cal.calibrate("unchained", 5, 1, tmp_path / "study2", jobs=1, sets_dir=sets, progress=False, envelope_of=str(plain))
    assert "bed_initial_porosity" not in fitted_keys(load_set(str(sets / "unchained.toml")).meta["fitted_to"])
    with pytest.raises(SceneError, match="not both"):
        cal.calibrate("x", 5, 1, tmp_path / "s3", sets_dir=sets, progress=False, envelope=0.1, envelope_of="reduced5")
    with pytest.raises(SceneError, match="records no envelope"):
        cal.calibrate("x", 5, 1, tmp_path / "s4", sets_dir=sets, progress=False, envelope_of="table1")


def test_the_demos_paper_scale_column_is_predicted() -> None:
    """Issue 28, item 5: make demo's paper-scale specimens are the paper's own model at its
    scale, a set fitted to nothing, so that the demo keeps numbers that are predictions; the
    shipped decks without a set name that set as the table's."""
    from spdem.scenes.scene import README_SETS
    from spdem.studies.demo import PAPER_SET

    assert PAPER_SET == README_SETS["paper"]
    assert load_set(PAPER_SET).meta["fitted_to"] == []
    assert load_set(README_SETS["reduced"]).meta["fitted_to"]  # the reduced column: calibrated
