"""Small, fast versions of every scene run in LIGGGHTS, with physical assertions.

Reduced scale (r_i = 1.1 mm); sizes cut down where a scene allows it (short cylinder,
10-agglomerate bed in a narrow cylinder). Each test reads the deck's own output tables.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest

from spdem.measurements.run_numbers import read_bed_load
from spdem.running.runner import run_dir
from spdem.scenes import render
from spdem.scenes.spheres import read_spheres
from spdem.scenes.template_library import measure_agglomerate
from tests.lmp import read_table
from tests.scenes.beds import LOADED_39C, SMALL_BED, TINY_BED


def run(d: Path, nprocs: int = 1, timeout: float = 600) -> str:
    r = run_dir(d, nprocs=nprocs, timeout=timeout, force=True)
    out = (d / "run.out").read_text()
    assert r.ok, f"{d} failed: {r.message}\n" + "\n".join(out.splitlines()[-20:])
    return out


def words(out: str, key: str) -> dict[str, float]:
    line = [ln for ln in out.splitlines() if ln.startswith(key)][-1].split()
    res = {}
    for i in range(1, len(line) - 1):
        try:
            res[line[i]] = float(line[i + 1])
        except ValueError:
            pass
    return res


# ------------------------------------------------------------------ agglomerate
@pytest.fixture(scope="module")
def agglomerate(liggghts, tmp_path_factory) -> Path:
    d = tmp_path_factory.mktemp("agg")
    render("agglomerate", {"radius": 5.5e-3}, d)
    run(d)
    return d


@pytest.mark.slow
def test_agglomerate_packing_and_coordination(agglomerate):
    m = measure_agglomerate(agglomerate)
    assert m["n"] == 63  # 0.5 (5.5/1.1)^3
    assert 0.45 <= m["packing_fraction"] <= 0.56, m  # paper 0.5
    assert m["core_packing_fraction"] > m["packing_fraction"]
    assert 4.9 <= m["coordination"] <= 6.0, m  # paper 5.26-5.27
    out = (agglomerate / "run.out").read_text()
    printed = words(out, "AGGLOMERATE")
    assert printed["coordination"] == pytest.approx(m["coordination"], rel=1e-9)
    relaxed = words(out, "RELAXED")
    assert relaxed["broken"] == 0 and relaxed["bonds"] == printed["bonds"]  # holds together, stress-free
    sf = read_spheres(agglomerate / "agglomerate.txt")
    assert sf.n == 63 and np.allclose(sf.xyz.mean(0), 0, atol=1e-9)
    assert sf.header["bond_gap"] == pytest.approx(0.001)


@pytest.mark.slow
@pytest.mark.mpi
def test_agglomerate_on_two_ranks_packs_as_on_one(agglomerate, tmp_path):
    """The packing is a dynamic, chaotic process: on 2 ranks the sums' order differs and the
    sub-particles end elsewhere, so the agglomerate is another sample of the same recipe. Its
    packing and coordination agree with the 1-rank one within the seed-to-seed scatter (measured:
    2 ranks 0.5089 / 5.49 against 0.5056 / 5.43; another seed on 1 rank 0.4912 / 5.24), the same
    sub-particles and bonds holding."""
    from tests.lmp import atoms_per_rank

    render("agglomerate", {"radius": 5.5e-3}, tmp_path)
    out = run(tmp_path, nprocs=2)
    assert atoms_per_rank((tmp_path / "log.liggghts").read_text())[-1][2] > 0, "a rank holds no atom"
    one, two = measure_agglomerate(agglomerate), measure_agglomerate(tmp_path)
    assert two["n"] == one["n"] == 63
    assert two["packing_fraction"] == pytest.approx(one["packing_fraction"], abs=0.02), (one, two)
    assert two["coordination"] == pytest.approx(one["coordination"], abs=0.3), (one, two)
    relaxed = words(out, "RELAXED")
    assert relaxed["broken"] == 0 and relaxed["bonds"] == words(out, "AGGLOMERATE")["bonds"]


@pytest.mark.slow
def test_friction_while_packing_gives_a_looser_agglomerate(agglomerate, tmp_path):
    """Frictional packing (mu 0.5, translation only) jams before random close packing:
    measured on the 7.5 mm reduced sphere, core 0.51 against 0.65, coordination 3.6 against 5.6."""
    dense, loose = tmp_path / "dense", tmp_path / "loose"
    render("agglomerate", {"radius": 7.5e-3}, dense)
    render("agglomerate", {"radius": 7.5e-3, "pack_friction": 0.5}, loose)
    run(dense)
    out = run(loose)
    md, ml = measure_agglomerate(dense), measure_agglomerate(loose)
    assert md["n"] == ml["n"] == 158
    assert ml["core_packing_fraction"] < md["core_packing_fraction"] - 0.07, (md, ml)
    assert ml["coordination"] < md["coordination"] - 1.0, (md, ml)
    assert ml["support_radius"] > md["support_radius"]
    assert words(out, "RELAXED")["broken"] == 0  # still holds together


# ------------------------------------------------------------------ tensile
@pytest.fixture(scope="module")
def short_cylinder(liggghts, tmp_path_factory) -> Path:
    d = tmp_path_factory.mktemp("cyl")
    render("agglomerate", {"shape": "cylinder", "radius": 5.5e-3, "length": 0.022}, d)
    run(d)
    return d / "agglomerate.txt"


@pytest.mark.slow
def test_tensile_carries_load_then_fails(short_cylinder, tmp_path):
    render("tensile", {"template": str(short_cylinder), "strain_max": 0.06, "dump_strains": ""}, tmp_path)
    out = run(tmp_path)
    t = read_table(tmp_path / "tensile.txt")
    smax, imax = t["stress"].max(), int(np.argmax(t["stress"]))
    assert smax > 1e5, "the bonded specimen carries a tensile stress"
    assert 0.002 < t["strain"][imax] < 0.05
    assert np.all(np.diff(t["strain"]) > 0) and t["strain"][-1] == pytest.approx(0.06, abs=0.002)
    assert t["broken"][0] == 0 and t["broken"][-1] > 0 and np.all(np.diff(t["broken"]) >= 0)
    assert abs(t["stress"][-10:]).max() < 0.3 * smax, "after the peak the specimen has failed"
    # no sub-particle lost during the pull: the table's atom count (every row, the last one at the
    # end of the pull) is the specimen's, which is the template's
    n = json.loads((tmp_path / "manifest.json").read_text())["context"]["nspheres"]
    assert words(out, "SPECIMEN")["atoms"] == n
    assert np.all(t["atoms"] == n), f"atoms lost during the pull: {t['atoms'].min():g} of {n}"


# ------------------------------------------------------------------ compression
def test_compression_plate_force_rises_to_40_percent(liggghts, tmp_path):
    render(
        "compression",
        {"plate_speed": 0.1, "strain_max": 0.42, "output_strain": 0.005, "dump_strains": "0,0.4"},
        tmp_path,
    )
    out = run(tmp_path)
    t = read_table(tmp_path / "compression.txt")
    spec = words(out, "SPECIMEN")
    assert spec["atoms"] == 158
    assert t["strain"][-1] >= 0.4 and np.all(np.diff(t["gap"]) < 0)
    assert t["force"][0] < 0.05 * t["force"].max(), "plates start just clear of the agglomerate"
    loading = (t["strain"] > 0.05) & (t["strain"] < 0.1)
    assert np.all(t["force_top"][loading] > 0) and np.all(t["force_bottom"][loading] > 0), "squeezed from both sides"
    # quasi-static: the plates push equally. Momentum bounds the mean difference over a window of
    # duration T by m v / T (0.1 % of the force here); the table samples instantaneous forces, whose
    # unresolved fluctuations leave the sampled means apart by about 1 % (measured 0.75 % over
    # 5-10 % strain, 0.21 % over 5-40 %)
    squeezed = (t["strain"] > 0.05) & (t["strain"] < 0.4)
    for window, tol in ((loading, 0.02), (squeezed, 0.01)):
        top, bottom = t["force_top"][window].mean(), t["force_bottom"][window].mean()
        assert abs(top - bottom) < tol * t["force"][window].mean(), ("plate forces", top, bottom)
    assert t["stress"].max() > 1e5 and t["strain"][np.argmax(t["stress"])] > 0.05
    assert np.all(np.diff(t["broken"][t["atoms"] == t["atoms"][0]]) >= 0)
    assert sorted(p.name for p in tmp_path.glob("dump.compression_e*")) == [
        "dump.compression_e0.000",
        "dump.compression_e0.400",
    ]


# ------------------------------------------------------------------ bed: generation and compression
# SMALL_BED (tests/scenes/beds.py), settled once per session: the fixture small_bed (conftest.py)


@pytest.mark.slow
def test_bed_settles_at_rest_with_porosity_in_range(small_bed):
    out = (small_bed / "run.out").read_text()
    assert "INSERTED atoms 630 agglomerates 10" in out
    assert "SETTLED at rest" in out
    b = words(out, "BED")
    assert b["ke_ratio"] < 1e-3, "kinetic energy below 0.1 % of the bed's potential energy"
    # a 10-agglomerate bed in a cylinder 2.5 agglomerate diameters wide: walls loosen it.
    # Measured 0.5666 on 1 rank and 0.5676 on 2 (the paths part at round-off); the band is
    # about 15 times that spread. Outside it: the same bed settled with friction 0.5 (0.586),
    # e.g. a settling aid left on through the final rest check.
    assert 0.55 <= b["porosity"] <= 0.585, b
    t = read_table(small_bed / "bed.txt")
    assert t["height"][-1] < t["height"][0], "the bed fell and settled"
    assert (small_bed / "bed.restart").stat().st_size > 0
    assert b["broken"] < 0.05 * b["intact"], "settling at 30 C breaks few bonds"
    # agglomerate ids: one integer per agglomerate, as inserted
    from spdem.readers.dump import read_dump

    f = read_dump(small_bed / "bed.dump")[-1]
    assert len(np.unique(f["f_agglomerateID"])) == 10


@pytest.mark.slow
def test_bed_resumes_in_the_phase_it_was_in(small_bed, tmp_path):
    """A bed interrupted in its final rest check (after the settling drag was removed) resumes
    there: no drag again, the check at most final_time from where it began, and the same bed.
    (Before: a resumed bed went through the drag phase again, and its loops counted their
    chunks from the resume.)"""
    import shutil

    d = tmp_path / "bed"
    shutil.copytree(small_bed, d)
    ref_out = (small_bed / "run.out").read_text()
    drag_off = words(ref_out, "DRAG_OFF")["time"]
    phase = (d / "bed_phase.in").read_text()
    assert "phase equal 2" in phase and "t_final" in phase
    (d / "done.json").unlink()
    r = run_dir(d, nprocs=1, timeout=600)
    assert r.ok and r.resumed, r.message
    out = (d / "run.out").read_text()
    t = read_table(d / "bed.txt")  # raw rows: the first run's, then the resumed run's
    back = np.flatnonzero(np.diff(t["step"]) <= 0)
    assert back.size == 1 and t["time"][back[0] + 1] > drag_off, "resumed in the final rest check"
    assert "DRAG_OFF" not in out, "the drag was applied again after the resume"
    assert "SETTLED at rest" in out
    b, ref = words(out, "BED"), words(ref_out, "BED")
    final_time = json.loads((d / "manifest.json").read_text())["parameters"]["final_time"]
    assert b["time"] <= drag_off + final_time + 1e-9, "the final check lasts at most final_time from its start"
    assert b["porosity"] == pytest.approx(ref["porosity"], abs=0.003)
    # its first check compares the height with the height at the restart, one check before it (as
    # every check of the uninterrupted run compares with the one before), not with none: a resumed
    # final check is not one check shorter. The uninterrupted run's table brackets that height.
    r = words(out, "REST_REFERENCE")
    times, surface = t["time"][: back[0] + 1], t["surface"][: back[0] + 1]
    assert r["time"] > drag_off, "the restart is after the final check's start"
    i = np.flatnonzero(times <= r["time"])[-1]
    assert times[i + 1] > r["time"], "a row of the uninterrupted run after the restart"
    lo, hi = sorted((surface[i], surface[i + 1]))
    assert lo - 1e-9 <= r["surface"] <= hi + 1e-9, (r, lo, hi)


@pytest.mark.slow
def test_a_bed_still_sinking_when_its_final_check_ends_is_not_at_rest(small_bed, tmp_path):
    """The rest verdict is that of the last check. The small bed resumed in its final rest check
    with a height tolerance no moving bed meets (1e-9 r_i): calm (kinetic energy below the
    threshold) but the check's time runs out, so it is NOT at rest. (Before: the verdict tested the
    height again after the loop had moved its reference to the present height, and said at rest.)"""
    import shutil

    d = tmp_path / "bed"
    shutil.copytree(small_bed, d)
    render("bed_generation", {**SMALL_BED, "h_tol": 1e-9}, d)
    (d / "done.json").unlink()
    r = run_dir(d, nprocs=1, timeout=600)
    assert r.ok and r.resumed, r.message
    out = (d / "run.out").read_text()
    b = words(out, "BED")
    assert b["ke_ratio"] < 1e-3, "calm: only the height test can fail"
    assert re.search(r"^SETTLED NOT at rest \(final_time reached\)", out, re.M), out[-2000:]
    assert not re.search(r"^SETTLED at rest", out, re.M)


def test_bed_porosity_is_eq6_of_the_highest_top(liggghts, tmp_path):
    """Eq. 6 in the bed_generation deck on atoms placed by hand: 2 agglomerates' worth of
    sub-particles on a loose lattice (no two within bonding distance), one of them alone at
    z = 0.03 m. The deck's porosity must be 1 - N (4/3) pi R^3 / (pi R_cyl^2 H), N = 2,
    R = 5.5 mm (the agglomerate radius), R_cyl = 14 mm, H = 0.03 m + r_i (the highest
    sub-particle top). Run for one step and one check of 1e-4 s: the atoms fall 5e-8 m."""
    from spdem.scenes.material import material
    from spdem.scenes.packing import write_bed_data
    from spdem.targets import PAPER

    rc, n_agg, z_top = 0.014, 2, 0.03
    render(
        "bed_generation",
        {
            "n_agg": n_agg,
            "cyl_radius": rc,
            "cyl_height": 0.07,
            "drag_time": 0,
            "check_time": 1e-4,
            "max_time": 1e-4,
            "restart_time": 0,
        },
        tmp_path,
    )
    ctx = json.loads((tmp_path / "manifest.json").read_text())["context"]
    r = material("reduced").r_sub
    n = n_agg * ctx["nspheres"]
    side = np.arange(-2.5, 2.6) * 3 * r  # 6 x 6 columns, 3 r_i apart
    grid = np.array([(x, y, 0.01 + 3 * r * k) for k in range(8) for x in side for y in side])
    pts = np.vstack([grid[: n - 1], [[0.0, 0.0, z_top]]])
    assert np.hypot(pts[:, 0], pts[:, 1]).max() + r < rc and pts[:-1, 2].max() < z_top - 2 * r
    write_bed_data(tmp_path / "bed_atoms.data", [pts], r, material("reduced").density, ctx["box"])
    out = run(tmp_path)
    assert f"INSERTED atoms {n} " in out and " bonds 0" in out
    b = words(out, "BED")
    height = z_top + r
    expected = 1 - n_agg * 4 / 3 * np.pi * PAPER.bed_agglomerate_radius**3 / (np.pi * rc**2 * height)
    assert b["height"] == pytest.approx(height, abs=1e-6)
    assert b["porosity"] == pytest.approx(expected, abs=1e-5)


def _window_steps(porosity: np.ndarray, window: int, min_checks: int) -> tuple[int, float]:
    """From a loaded bed's porosity at checks 1, 2, ... (row k = check k): the first check n at which
    the whole window (the last ``window`` checks before it) is not within a tolerance that the newest
    ``window - 1`` of them are within, no earlier check being steady at it; (n, that tolerance)."""
    for n in range(max(window, min_checks) + 1, len(porosity) + 1):
        d = np.abs(porosity[n - 1] - porosity[n - 1 - np.arange(1, window + 1)])
        if d[-1] <= d[:-1].max():
            continue
        tol = 0.5 * (d[:-1].max() + d[-1])
        earlier = [
            np.abs(porosity[m - 1] - porosity[m - 1 - np.arange(1, window + 1)]).max() < tol
            for m in range(max(window, min_checks) + 1, n)
        ]
        if not any(earlier):
            return n, float(tol)
    raise AssertionError(f"no check where only the oldest of the window differs: {porosity}")


@pytest.mark.slow
def test_the_steady_verdict_is_the_whole_windows(small_bed, tmp_path):
    """A loaded bed ends at max_time just where its last 3 checks are within steady_tol of the newest
    porosity and the 4th is not: NOT steady (the window is 4 checks). The tolerance and the end are
    read from the same bed run first with a tolerance none meets (both runs follow the same path).
    (Before: the verdict tested the window again after the loop had shifted it by one: 3 checks.)"""
    a, b = tmp_path / "a", tmp_path / "b"
    render("bed_compression", {"bed": str(small_bed), **LOADED_39C, "steady_tol": 1e-9, "max_time": 0.05}, a)
    assert "STEADY NOT reached" in run(a)
    ctx = json.loads((a / "manifest.json").read_text())["context"]
    t = read_table(a / "bed_compression.txt")
    assert np.allclose(t["time_load"] / ctx["check_time"], np.arange(1, len(t["time_load"]) + 1)), "a row per check"
    n, tol = _window_steps(t["porosity"], ctx["window_checks"], ctx["min_checks"])
    render(
        "bed_compression",
        {"bed": str(small_bed), **LOADED_39C, "steady_tol": tol, "max_time": (n - 0.25) * ctx["check_time"]},
        b,
    )
    out = run(b)
    tb = read_table(b / "bed_compression.txt")
    assert len(tb["porosity"]) == n and tb["porosity"][-1] == pytest.approx(t["porosity"][n - 1], abs=1e-12)
    assert re.search(r"^STEADY NOT reached", out, re.M), (n, tol, out[-1500:])


@pytest.mark.slow
def test_loaded_plate_goes_down_and_stops(small_bed, tmp_path):
    render("bed_compression", {"bed": str(small_bed), **LOADED_39C}, tmp_path)
    out = run(tmp_path)
    t = read_table(tmp_path / "bed_compression.txt")
    assert "STEADY porosity stopped changing" in out, "the plate comes to rest within max_time"
    assert t["height"][-1] < t["height"][0] - 1e-3, "the loaded plate moved down"
    last = t["time_load"] > t["time_load"][-1] - 0.012
    assert np.ptp(t["porosity"][last]) < 0.003 * 2
    assert t["porosity"][-1] < t["porosity"][0]
    force = 3.0e3 * np.pi * 0.014**2
    # the load is the load: the plate force averaged over every step of the loaded phase (each
    # row is the mean of its interval) is W within 5 % (momentum: the plate starts and ends at rest)
    loaded = t["time_load"] > 0
    assert np.mean(t["plate_force"][loaded]) == pytest.approx(force, rel=0.05)
    assert np.all(t["plate_force_rms"][loaded] >= 0)
    # time zero is contact: the plate is laid on the bed's highest sub-particle, so the first
    # row's porosity is the ramped bed's (the same eq. 6 height: the highest top)
    from spdem.measurements.run_numbers import read_bed_load

    ramped = words(out, "RAMPED")
    assert read_bed_load(tmp_path)["porosity"][0] == pytest.approx(ramped["porosity"], abs=0.003)
    ramp = read_table(tmp_path / "ramp.txt")
    # the ramp: ln f linear in the step, through f = 1 at step 0, down to about 0.015
    slope = np.log(ramp["factor"][:-1]) / ramp["step"][:-1]
    assert np.allclose(slope, slope[0], rtol=1e-3)
    assert ramp["factor"][-1] == pytest.approx(0.015, rel=0.1)
    assert np.all(np.diff(ramp["factor"]) < 0)


@pytest.mark.slow
def test_loaded_run_resumes_where_it_was_interrupted(small_bed, tmp_path):
    """A restart in the middle of a loaded run (hard case of issue 6, scene level): the run is
    made once to the end; then resumed from the older of its two periodic restart files, as
    after an interruption before the newer one was written (the newer may be at the run's very
    end, where a resume would only carry on past it). The servo plate must come back where it
    was (not re-placed on the bed): the heights at the steps both runs print agree; and the
    resumed run must end in the same state."""
    values = {"bed": str(small_bed), **LOADED_39C, "restart_time": 0.004}
    render("bed_compression", values, tmp_path)
    run(tmp_path)
    ref = read_table(tmp_path / "bed_compression.txt")
    ref_final = words((tmp_path / "run.out").read_text(), "BEDLOAD")
    from spdem.running.runner import restart_file

    rs = restart_file(tmp_path)
    assert rs is not None
    rs.unlink()  # interrupted before the newer restart
    assert restart_file(tmp_path) is not None
    (tmp_path / "done.json").unlink()
    r = run_dir(tmp_path, nprocs=1, timeout=600)
    assert r.ok and r.resumed, r.message
    out = (tmp_path / "run.out").read_text()
    t = read_table(tmp_path / "bed_compression.txt")  # every row: the reference, then the resumed ones
    n_ref = len(ref["step"])
    again = {k: v[n_ref:] for k, v in t.items()}  # rows the resumed run appended
    assert np.all(t["atoms"] == t["atoms"][0])
    assert len(again["step"]) > 0 and again["step"][0] > ref["step"][0], "resumed inside the loaded phase"
    common = np.intersect1d(again["step"], ref["step"])
    assert common.size >= 2, "the resumed rows share output steps with the reference"
    for k in range(len(again["step"])):
        i = np.flatnonzero(ref["step"] == again["step"][k])
        if i.size:  # the same step in both runs
            assert again["height"][k] == pytest.approx(ref["height"][i[0]], abs=2e-5), (
                f"plate height at step {again['step'][k]:.0f}: resumed {again['height'][k]} vs {ref['height'][i[0]]}"
            )
    final = words(out, "BEDLOAD")
    assert final["porosity"] == pytest.approx(ref_final["porosity"], abs=2e-3)
    assert final["atoms"] == ref_final["atoms"] and final["broken"] == ref_final["broken"]


@pytest.mark.slow
def test_a_resumed_loaded_run_ends_at_max_time(small_bed, tmp_path):
    """The load loop counts its checks from where it starts: a run resumed late in its loaded
    phase must still end at max_time of load, not max_time after the resume (it did: the
    39 C, 4.7 kPa bed resumed at 0.045 s ran to 0.140 s with max_time 0.1)."""
    values = {
        "bed": str(small_bed),
        "temperature": 39,
        "load": 3.0,
        "ramp_time": 0.002,
        "steady_tol": 1e-9,
        "min_time": 0.004,
        "steady_window": 0.008,
        "max_time": 0.02,
        "restart_time": 0.008,
        "dump_final": False,
    }
    render("bed_compression", values, tmp_path)
    run(tmp_path)
    ref = read_table(tmp_path / "bed_compression.txt")
    assert ref["time_load"][-1] == pytest.approx(0.02, rel=0.05)
    contact = read_bed_load(tmp_path)
    assert contact["time_load"][0] == pytest.approx(0.0, abs=1e-6)
    (tmp_path / "done.json").unlink()
    r = run_dir(tmp_path, nprocs=1, timeout=600)
    assert r.ok and r.resumed, r.message
    t = read_table(tmp_path / "bed_compression.txt")
    assert len(t["step"]) > len(ref["step"]), "the resumed run appended rows"
    assert t["time_load"][-1] <= ref["time_load"][-1] * (1 + 1e-9), (
        f"resumed run ran to {t['time_load'][-1]:.4f} s of load, max_time 0.02"
    )
    # the curve still starts at contact (the resume prints its own LOAD_START, later in time)
    again = read_bed_load(tmp_path)
    assert again["time_load"][0] == pytest.approx(0.0, abs=1e-6) and again["porosity"][0] == contact["porosity"][0]


TINY_LOAD = {
    "temperature": 39,
    "load": 3.0,
    "ramp_time": 0.002,
    "steady_window": 0.008,
    "min_time": 0.004,
    "max_time": 0.03,
    "steady_tol": 0.003,
    "restart_time": 0.0,
    "dump_final": False,
}
# 1 and 2 ranks sum the contact forces in another order: the paths part at round-off and the
# bed comes to rest a little differently (measured: the 10-agglomerate bed 0.5666 on 1 rank,
# 0.5676 on 2; this tiny bed 0.5194 and 0.5192, loaded 0.4349 on both with 21 broken bonds on
# both); bond counts are the same. The tolerance is five times the largest of those gaps.
TWO_RANK_POROSITY_TOL = 0.005


@pytest.mark.slow
@pytest.mark.mpi
def test_bed_scenes_on_two_ranks_agree_with_one(liggghts, tmp_path):
    """bed_generation and bed_compression of a 6-agglomerate bed on 1 and on 2 ranks (the
    decks split the cylinder across ranks: processors * * 1): the same atoms and bonds, the
    porosity settled and under load within TWO_RANK_POROSITY_TOL."""
    beds, loads = {}, {}
    for n in (1, 2):
        d = tmp_path / f"bed{n}"
        render("bed_generation", TINY_BED, d)
        beds[n] = words(run(d, nprocs=n), "BED")
    for n in (1, 2):
        d = tmp_path / f"load{n}"
        render("bed_compression", {"bed": str(tmp_path / "bed1"), **TINY_LOAD}, d)
        loads[n] = words(run(d, nprocs=n), "BEDLOAD")
    assert beds[2]["atoms"] == beds[1]["atoms"] and beds[2]["intact"] == beds[1]["intact"]
    assert beds[2]["porosity"] == pytest.approx(beds[1]["porosity"], abs=TWO_RANK_POROSITY_TOL)
    assert loads[2]["atoms"] == loads[1]["atoms"]
    assert loads[2]["porosity"] == pytest.approx(loads[1]["porosity"], abs=TWO_RANK_POROSITY_TOL)
    assert abs(loads[2]["broken"] - loads[1]["broken"]) <= max(3, 0.1 * loads[1]["broken"])


@pytest.mark.slow
def test_unloaded_bed_has_no_plate_and_stays(small_bed, tmp_path):
    render(
        "bed_compression",
        {
            "bed": str(small_bed),
            "temperature": 35,
            "load": 0,
            "ramp_time": 0.003,
            "steady_window": 0.012,
            "min_time": 0.0,
            "max_time": 0.1,
            "steady_tol": 0.003,
        },
        tmp_path,
    )
    out = run(tmp_path)
    assert not any(
        "servo" in ln or "plate.stl" in ln
        for ln in (tmp_path / "in.bed_compression").read_text().splitlines()
        if not ln.startswith("#")
    )
    t = read_table(tmp_path / "bed_compression.txt")
    assert np.all(t["plate_force"] == 0)
    assert "STEADY porosity stopped changing" in out
    # settled at rest at 30 C and softened to 35 C without a load, the bed stays within the steady
    # state's tolerance (measured 0.0003), where 0.5 kPa takes this small bed 0.163 down
    assert abs(t["porosity"][-1] - t["porosity"][0]) < 0.003


# ------------------------------------------------------------------ effects: lean deck against 'everything on'
@pytest.mark.slow
def test_everything_on_deck_costs_more(short_cylinder, tmp_path):
    from spdem.studies.effects import effects_saving

    res = effects_saving(
        tmp_path, "tensile", repeats=1, values={"template": str(short_cylinder), "strain_max": 0.02, "dump_strains": ""}
    )
    lean = (tmp_path / "lean" / "in.tensile").read_text()
    full = (tmp_path / "everything_on" / "in.tensile").read_text()
    assert "gravity" not in "\n".join(ln for ln in lean.splitlines() if not ln.startswith("#"))
    assert "fix             grav all gravity" in full and "dump            frames all custom 100" in full
    assert len(list((tmp_path / "everything_on").glob("dump.tensile"))) == 1
    # no timing is asserted (the machine is shared): the ratio is only recorded; what must hold is
    # that it was measured, and that the everything-on deck did the extra work (frames written)
    assert np.isfinite(res["ratio_loop_time"]) and res["ratio_loop_time"] > 0, res
    lean_out = sum(f.stat().st_size for f in (tmp_path / "lean").iterdir() if f.is_file())
    full_out = sum(f.stat().st_size for f in (tmp_path / "everything_on").iterdir() if f.is_file())
    assert full_out > 2 * lean_out, (full_out, lean_out)
    assert json.loads((tmp_path / "effects.json").read_text())["ratio_wall_time"] == pytest.approx(
        res["ratio_wall_time"]
    )


def test_tensile_run_resumes_from_its_restart_files(tmp_path):
    """restart_strain > 0: a long (ductile) tensile run writes restart.a/b and, interrupted,
    resumes from the newer: the same bonds and the stress within round-off of the run made at
    once (a restart changes the order of summation, not the physics); the ductile laws on
    (adhesion needs the specimen's agglomerate id, which the restart keeps)."""
    v = {"set": "reduced5_ductile", "strain_max": 0.03, "restart_strain": 0.01, "dump_strains": [0.0, 0.02]}
    render("tensile", v, tmp_path)
    run(tmp_path)
    ref = read_table(tmp_path / "tensile.txt")
    from spdem.running.runner import restart_file

    assert restart_file(tmp_path) is not None
    (tmp_path / "done.json").unlink()
    r = run_dir(tmp_path, nprocs=1, timeout=600)
    assert r.ok and r.resumed, r.message
    from spdem.readers.run_outputs import read_table as read_series

    t = read_series(tmp_path / "tensile.txt")  # the resumed rows replace those after the restart
    assert np.array_equal(t["step"], ref["step"])
    assert np.array_equal(t["broken"], ref["broken"]) and np.array_equal(t["intact"], ref["intact"])
    assert np.allclose(t["stress"], ref["stress"], rtol=0, atol=1e-3 * np.abs(ref["stress"]).max())
    assert (tmp_path / "dump.tensile_e0.020").is_file()


def test_a_run_resumed_from_a_restart_at_its_last_step_finishes(tmp_path):
    """Interrupted after its last restart file (written at the final step) but before done.json:
    the resumed deck has nothing left to run and still prints its result (the computes are made
    current by a run of 0 steps; without it LIGGGHTS stops with "Compute used in variable between
    runs is not current"). The extra effects are defined again (a restart keeps no fixes)."""
    v = {"set": "reduced5", "strain_max": 0.02, "restart_strain": 0.01, "effects_all": True}
    render("tensile", v, tmp_path)
    run(tmp_path)
    from spdem.readers.run_outputs import read_table as read_series

    ref = read_series(tmp_path / "tensile.txt")
    (tmp_path / "done.json").unlink()
    r = run_dir(tmp_path, nprocs=1, timeout=600)
    assert r.ok and r.resumed, r.message
    log = (tmp_path / "log.resume1.liggghts").read_text()
    assert "TENSILE_DONE" in log and "fix             grav all gravity" in log
    t = read_series(tmp_path / "tensile.txt")
    assert all(np.array_equal(t[k], ref[k]) for k in ("step", "stress", "broken")), "the table as it was"


def test_a_tensile_run_stops_at_failure_with_the_same_numbers(tmp_path):
    """stop_fraction: a brittle specimen (no strength scatter) stops soon after it parts, its
    numbers (maximum, strain at it, yield, elongation) those of the run to strain_max; a
    specimen whose stress never falls that far runs to the end."""
    from spdem.measurements.run_numbers import tensile_numbers

    brittle = {
        "set": "reduced5",
        "strength_weibull": 0,
        "kt_ratio": 0.2857,
        "strain_max": 0.10,
        "output_strain": 0.0005,
        "dump_strains": "",
    }
    numbers, ends = {}, {}
    for f in (0.0, 0.05):
        d = tmp_path / f"stop{f:g}"
        render("tensile", {**brittle, "stop_fraction": f}, d)
        run(d)
        r = tensile_numbers(d)
        numbers[f], ends[f] = r["numbers"], float(r["table"]["strain"][-1])
    assert ends[0.0] == pytest.approx(0.1, abs=1e-3) and ends[0.05] < 0.07, ends
    assert "TENSILE_STOPPED" in (tmp_path / "stop0.05" / "log.liggghts").read_text()
    for k in ("max_stress", "strain_at_max", "end_of_linearity", "elongation"):
        assert numbers[0.05][k] == pytest.approx(numbers[0.0][k], rel=1e-6), k


@pytest.mark.slow
@pytest.mark.mpi
def test_specimens_on_two_ranks_agree_with_one(short_cylinder, tmp_path):
    """The tensile cylinder up to 1 % strain and the compression sphere up to 10 % (no bond broken
    in either) on 1 and on 2 ranks, both ranks holding sub-particles: the same curves to 1e-9 of
    their peaks. Before a break the runs differ only by the order of the force sums (measured:
    1.1e-14 and 1.9e-13 of the peak), which an elastic, quasi-static response does not amplify."""
    from tests.lmp import atoms_per_rank

    curves = {}
    for n in (1, 2):
        for scene, values in (
            ("tensile", {"template": str(short_cylinder), "strain_max": 0.01}),
            ("compression", {"plate_speed": 0.1, "strain_max": 0.1, "output_strain": 0.005}),
        ):
            d = tmp_path / f"{scene}{n}"
            render(scene, {**values, "dump_strains": ""}, d)
            run(d, nprocs=n)
            curves[scene, n] = read_table(d / f"{scene}.txt")
            if n == 2:
                assert atoms_per_rank((d / "log.liggghts").read_text())[-1][2] > 0, f"{scene}: a rank holds no atom"
    for scene in ("tensile", "compression"):
        one, two = curves[scene, 1], curves[scene, 2]
        assert np.array_equal(one["strain"], two["strain"]) and one["broken"][-1] == two["broken"][-1] == 0, scene
        assert np.allclose(two["stress"], one["stress"], rtol=0, atol=1e-9 * np.abs(one["stress"]).max()), scene
