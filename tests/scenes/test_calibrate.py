"""The calibration command (spdem.studies.calibrate): targets scored in units of their
tolerance, a resumable optuna study, a set file written with what it was fitted to."""

from __future__ import annotations

import csv
from pathlib import Path

import pytest

from spdem.measurements.run_numbers import whole_fraction
from spdem.scenes.errors import SceneError
from spdem.scenes.sets import load_set
from spdem.studies.calibrate import SPACE_COARSE, bed_comment, calibrate, score, shipped_twins, space_for, study_count
from spdem.targets import TARGETS, Target


def test_errors_are_in_units_of_the_tolerance() -> None:
    rel = Target("x", 4.9e5, 0.10, "relative", "")
    assert rel.error(4.9e5 * 1.1) == pytest.approx(1.0) and rel.error(4.9e5 * 0.8) == pytest.approx(-2.0)
    ab = Target("e", 0.03, 0.005, "absolute", "")
    assert ab.error(0.04) == pytest.approx(2.0)
    one = Target("w", 0.9, 0.05, "at_least", "")
    assert one.error(1.0) == 0.0 and one.error(0.8) == pytest.approx(-2.0)
    assert rel.error(None) == 10.0  # a number the run did not give scores as a miss
    perfect = {t.name: t.paper for t in TARGETS}
    total, errors = score(perfect)
    assert total == 0.0 and set(errors) == {t.name for t in TARGETS}


def test_the_set_header_says_whether_the_bed_met_its_porosity() -> None:
    beds = [(0.0, 0.4383), (0.3, 0.4898), (-0.0832, 0.43005)]
    assert "missed by 5e-05" in bed_comment(-0.0832, beds, 0.41)[0]  # 0.43005: outside 0.41 +- 0.02
    assert "(met;" in bed_comment(0.0, [(0.0, 0.425)], 0.41)[0]
    assert bed_comment(0.0, [], 0.41) == []  # no bed stage (the paper's scale)


def test_the_set_header_counts_the_trials_measured_apart_from_the_others() -> None:
    """The paper_fitted_gas study held 104 trials, 4 of them interrupted by signals: its header
    said '104 trials' for the 100 measured."""
    assert study_count([1] * 104, [1] * 100) == "100 trials measured, 4 not (interrupted or failed)"
    assert study_count([1] * 2, [1] * 2) == "2 trials measured"


def test_a_shattered_sphere_is_not_whole(tmp_path: Path) -> None:
    """A compression frame with no sub-particle left (the pieces flew out of the box) reads as
    whole 0 (a number the study can score), not an error; no frame: no number."""
    frame, pairs = tmp_path / "dump.compression_e0.400", tmp_path / "bonds.compression_e0.400"
    assert whole_fraction(frame, pairs) is None
    frame.write_text(
        "ITEM: TIMESTEP\n225505\nITEM: NUMBER OF ATOMS\n0\nITEM: BOX BOUNDS ff ff ff\n"
        "-0.02 0.02\n-0.02 0.02\n-0.01 0.01\nITEM: ATOMS id x y z radius f_brokenBonds f_intactBonds\n"
    )
    pairs.write_text(
        "ITEM: TIMESTEP\n225505\nITEM: NUMBER OF ENTRIES\n0\nITEM: BOX BOUNDS ff ff ff\n"
        "-0.02 0.02\n-0.02 0.02\n-0.01 0.01\nITEM: ENTRIES c_bondpairs[1] c_bondpairs[2] c_bondpairs[4]\n"
    )
    assert whole_fraction(frame, pairs) == 0.0


@pytest.mark.slow
def test_a_small_study_writes_a_set_and_resumes(liggghts: Path, tmp_path: Path) -> None:
    sets = tmp_path / "sets"
    out = tmp_path / "study"
    s = calibrate("tiny", 5, 2, out, jobs=1, bed=False, sets_dir=sets, progress=False)
    assert s["trials"] == 2 and (out / "study.db").is_file()
    rows = list(csv.DictReader((out / "trials.csv").open()))
    assert len(rows) == 2
    # each trial's score is the targets' own of its numbers (as the table records them), and the
    # set is the best trial's sample
    from spdem.targets import TARGETS

    for r in rows:
        numbers = {t.name: (float(r[t.name]) if r.get(t.name) not in (None, "") else None) for t in TARGETS}
        assert float(r["score"]) == pytest.approx(score(numbers)[0], rel=1e-9), r
    best = min(rows, key=lambda r: float(r["score"]))
    assert s["best_trial"] == int(best["trial"]) and s["score"] == pytest.approx(float(best["score"]))
    assert (out / "trials.png").is_file() and (out / "trials.md").is_file()
    ps = load_set(str(sets / "tiny.toml"))
    sampled = [k for k, v in ps.parameters.items() if k in best and isinstance(v, float)]
    assert sampled and all(ps.parameters[k] == pytest.approx(float(best[k]), rel=1e-9) for k in sampled), sampled
    assert ps.meta["resolution"] == 5.0 and "tensile_max" in ps.meta["fitted_to"]
    assert ps.parameters["mu"] == 0.04  # kept from Table 1
    assert all(
        ps.template(k.split("_R")[0], float(k.split("_R")[1][:-2].replace("_", ".")) * 1e-3).is_file()
        for k in ps.templates
    )
    # the set is there now: the same call is refused; with force it does nothing more and
    # writes the same set (the study read again); one more trial resumes the study
    written = (sets / "tiny.toml").read_text()
    assert "(2 trials measured)" in written
    with pytest.raises(SceneError, match="tiny.toml exists"):
        calibrate("tiny", 5, 2, out, jobs=1, bed=False, sets_dir=sets, progress=False)
    again = calibrate("tiny", 5, 2, out, jobs=1, bed=False, sets_dir=sets, progress=False, force=True)
    assert again["trials"] == 2 and again["score"] == s["score"] and again["numbers"] == s["numbers"]
    assert (sets / "tiny.toml").read_text() == written
    more = calibrate("tiny", 5, 3, out, jobs=1, bed=False, sets_dir=sets, progress=False, force=True)
    assert more["trials"] == 3
    # a study of the paper's model is not resumed with creep searched too
    with pytest.raises(SceneError, match="laws"):
        calibrate("tiny", 5, 4, out, jobs=1, bed=False, sets_dir=sets, progress=False, laws=("creep",), force=True)


def test_a_study_on_another_recipe_takes_its_templates(liggghts: Path, tmp_path: Path) -> None:
    """--recipe gas: the set's templates are the gas recipe's (their header says so), the set
    records the recipe and the command; an envelope offset with it is refused."""
    sets = tmp_path / "sets"
    with pytest.raises(SceneError, match="recipe"):
        calibrate("tinyg", 5, 1, tmp_path / "s0", bed=False, sets_dir=sets, progress=False, recipe="gas", envelope=0.1)
    calibrate("tinyg", 5, 1, tmp_path / "study", jobs=1, bed=False, sets_dir=sets, progress=False, recipe="gas")
    ps = load_set(str(sets / "tinyg.toml"))
    assert ps.meta["recipe"] == "gas" and "--recipe gas" in ps.meta["made_by"]
    for key in ps.templates:
        shape, radius = key.split("_R")[0], float(key.split("_R")[1][:-2].replace("_", ".")) * 1e-3
        assert "structure gas: random gas" in ps.template(shape, radius).read_text().splitlines()[2]


def test_a_trial_stopped_by_a_signal_is_not_scored(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """A trial whose runs a SIGTERM ended is left unfinished (optuna: FAIL), not recorded as a
    failed region with the failure score, so that the resumed study does not learn from it."""
    import optuna

    import spdem.studies.calibrate as cal
    from spdem.running import runner

    def stopped(*_a, **_k):
        runner._STOPPING.set()
        raise RuntimeError("tensile failed: interrupted: the runner was stopped")

    monkeypatch.setattr(cal, "measure_specimens", stopped)
    out = tmp_path / "study"
    try:
        with pytest.raises(SceneError, match="no trial"):
            calibrate("tinys", 5, 1, out, bed=False, sets_dir=tmp_path / "sets", progress=False)
    finally:
        runner._STOPPING.clear()
    study = optuna.load_study(study_name="tinys", storage=f"sqlite:///{out / 'study.db'}")
    assert [t.state for t in study.trials] == [optuna.trial.TrialState.FAIL]


def test_creep_adds_its_dimensions_and_only_then() -> None:
    assert space_for(5) == SPACE_COARSE
    names = [d.name for d in space_for(5, ("creep",))]
    assert names[: len(SPACE_COARSE)] == [d.name for d in SPACE_COARSE]
    assert names[len(SPACE_COARSE) :] == ["creep_time", "creep_yield", "creep_max_stretch"]
    assert [d.lo for d in space_for(5, ("bingham",)) if d.name == "creep_yield"] == [0.3]
    assert "creep_hardening" in [d.name for d in space_for(5, ("hardening",))]
    for bad in (("plasticity",), ("creep", "bingham"), ("bingham", "hardening")):
        with pytest.raises(SceneError, match="laws"):
            space_for(5, bad)


@pytest.mark.slow
def test_a_study_with_creep_writes_its_creep_law(liggghts: Path, tmp_path: Path) -> None:
    sets = tmp_path / "sets"
    s = calibrate("tinyc", 5, 1, tmp_path / "study", jobs=1, bed=False, sets_dir=sets, progress=False, laws=("creep",))
    ps = load_set(str(sets / "tinyc.toml"))
    assert 2.0e-3 <= ps.parameters["creep_time"] <= 0.1 and ps.parameters["creep_exponent"] == -0.5
    assert 0.02 <= ps.parameters["creep_max_stretch"] <= 0.5 and "--laws creep" in ps.meta["made_by"]
    assert s["numbers"].get("tensile_max") is not None


def test_the_next_envelope_is_interpolated_between_the_nearest_bracketing_beds() -> None:
    """The porosity rises with the envelope offset, not linearly (at 7 per radius: 0.389 /
    0.438 / 0.490 at e = -0.144 / 0 / 0.3): the next offset comes from the nearest beds on
    either side of the target, else from the two closest."""
    from spdem.studies.calibrate import next_envelope

    two = [(0.0, 0.4383), (0.3, 0.4898)]
    assert next_envelope(two, 0.41) == pytest.approx(-0.1649, abs=1e-4)  # extrapolated
    three = two + [(-0.1442, 0.3893)]
    assert next_envelope(three, 0.41) == pytest.approx(-0.1442 + 0.0207 * 0.1442 / 0.049, abs=1e-4)
    assert -0.1442 < next_envelope(three, 0.41) < 0.0


def test_a_study_of_another_envelope_is_moved_aside(tmp_path: Path) -> None:
    """Trials made on one envelope's templates are not mixed with trials on another's."""
    import optuna

    from spdem.studies.calibrate import keep_study_of_envelope

    url = f"sqlite:///{tmp_path / 'study.db'}"
    optuna.create_study(study_name="s", storage=url).set_user_attr("envelope", -0.1442)
    notes: list[str] = []
    keep_study_of_envelope(tmp_path, -0.1442, notes.append)
    assert (tmp_path / "study.db").is_file() and not notes
    keep_study_of_envelope(tmp_path, -0.0833, notes.append)
    assert not (tmp_path / "study.db").exists() and (tmp_path / "study_envelope-0.1442.db").is_file()
    assert "moved aside" in notes[0]


def test_a_study_reuses_a_shipped_template_that_is_byte_identical(tmp_path: Path) -> None:
    shipped, new = tmp_path / "reduced5", tmp_path / "reduced5_visco"
    for d in (shipped, new):
        d.mkdir()
        (d / "sphere_R5.5mm.txt").write_text("1 0 0 0 0.001\n")
    (new / "cylinder_R5.5mm.txt").write_text("a structure of its own\n")
    got = shipped_twins({"sphere_R5_5mm": new / "sphere_R5.5mm.txt", "cylinder_R5_5mm": new / "cylinder_R5.5mm.txt"})
    assert got == {"sphere_R5_5mm": shipped / "sphere_R5.5mm.txt", "cylinder_R5_5mm": new / "cylinder_R5.5mm.txt"}
    assert sorted(f.name for f in new.iterdir()) == ["cylinder_R5.5mm.txt"]
    (new / "cylinder_R5.5mm.txt").write_text("1 0 0 0 0.001\n")  # now a twin of nothing: kept
    assert shipped_twins({"c": new / "cylinder_R5.5mm.txt"}) == {"c": new / "cylinder_R5.5mm.txt"}


def test_an_existing_set_is_refused_before_anything_is_made(tmp_path: Path) -> None:
    """``calibrate --fitted-set NAME`` with sets/NAME.toml there: an error naming the file, exit
    code 2, the set unchanged and no study folder or templates made; --force is checked further
    (it gets past the check and fails later, on a bad resolution here, before any run)."""
    from spdem.commands.scenes import main
    from spdem.studies.calibrate import check_set_name

    sets = tmp_path / "sets"
    sets.mkdir()
    shipped = sets / "shipped.toml"
    shipped.write_text("# calibrated\n")
    out = tmp_path / "study"
    with pytest.raises(SceneError, match=r"shipped\.toml exists.*--force"):
        calibrate("shipped", 5, 1, out, bed=False, sets_dir=sets, progress=False)
    assert shipped.read_text() == "# calibrated\n" and not out.exists()
    assert not (tmp_path / "templates").exists()
    assert check_set_name("shipped", sets, force=True) == shipped and check_set_name("new", sets) == sets / "new.toml"
    for bad in ("../x", "a/b", ""):
        with pytest.raises(SceneError, match="fitted-set"):
            check_set_name(bad, sets)
    # the command line: the shipped sets/ (reduced5 is one), refused with code 2, no results/ folder
    from spdem.checkout import SETS_DIR

    assert (SETS_DIR / "reduced5.toml").is_file()
    before = (SETS_DIR / "reduced5.toml").read_bytes()
    cli_out = tmp_path / "cli_study"
    assert (
        main(["calibrate", "--fitted-set", "reduced5", "--resolution", "5", "--trials", "1", "--out", str(cli_out)])
        == 2
    )
    assert (SETS_DIR / "reduced5.toml").read_bytes() == before and not cli_out.exists()


def test_a_trial_folder_is_read_again_only_as_it_was_measured(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """A trial measured once gives the same numbers when it is read again (a study re-read, or a
    new study in the same folder whose trial 0 has the same number): the compression's frame,
    deleted after the first reading, is not needed again, and a folder rendered with other values
    is run again, not read (before: compression_whole None, score +100, on the second reading)."""
    from spdem.checkout import ROOT
    from spdem.running.runner import RunResult
    from spdem.studies import specimens

    runs: list[str] = []

    def fake_run(d: Path, **_kw: object) -> RunResult:  # a finished run: its tables and frame
        runs.append(d.name)
        (d / "done.json").write_text('{"rc": 0}\n')
        (d / f"{d.name}.txt").write_text("table\n")
        if d.name == "compression":
            (d / "dump.compression_e0.400").write_text("frame\n")
            (d / "bonds.compression_e0.400").write_text("pairs\n")
        return RunResult(d, 0, 0.0)

    def fake_numbers(tdir: Path) -> dict[str, float | None]:  # whole only from the frame, as specimen_numbers
        c = tdir / "compression"
        whole = 0.95 if (c / "dump.compression_e0.400").is_file() else None
        return {"tensile_max": float(len((tdir / "tensile" / "in.tensile").read_text())), "compression_whole": whole}

    monkeypatch.setattr(specimens, "run_dir", fake_run)
    monkeypatch.setattr(specimens, "specimen_numbers", fake_numbers)
    tpl = ROOT / "templates" / "agglomerates" / "reduced5"
    templates = {"cylinder_R5_5mm": tpl / "cylinder_R5.5mm.txt", "sphere_R7_5mm": tpl / "sphere_R7.5mm.txt"}
    values = {"scale": "reduced", "sub_per_radius": 5.0, "kt_ratio": 0.3}
    first = specimens.measure_specimens(tmp_path / "0000", values, templates)
    assert first["compression_whole"] == 0.95 and runs == ["tensile", "compression"]
    assert not (tmp_path / "0000" / "compression" / "dump.compression_e0.400").exists()
    again = specimens.measure_specimens(tmp_path / "0000", values, templates)
    assert again == first and len(runs) == 2  # read, not run
    (tmp_path / "0000" / "numbers.json").unlink()  # a folder of before the record
    other = specimens.measure_specimens(tmp_path / "0000", {**values, "kt_ratio": 0.5}, templates)
    assert other["compression_whole"] == 0.95 and len(runs) == 4  # other values: both run again
    (tmp_path / "0000" / "numbers.json").unlink()
    resumed = specimens.measure_specimens(tmp_path / "0000", {**values, "kt_ratio": 0.5}, templates)
    assert resumed["compression_whole"] == 0.95 and runs[4:] == ["compression"]  # frame gone: only it again
