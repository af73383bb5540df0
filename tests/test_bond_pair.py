"""Two-sub-particle checks of model hooke/bond, each against a number known on paper.

Parameters are the paper's Table 1 (K_N 8e4 N/m, R_NB = R_TB = 1.6 N, mu 0.04,
r_i 5.5e-4 m, 900 kg/m3) with K_T = 2/7 K_N; see tests/decks/pair_common.in.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from tests.lmp import read_table, run_deck

R, RHO, KN, KT, MU, RNB, RTB = 5.5e-4, 900.0, 8.0e4, 2.2857e4, 0.04, 1.6, 1.6
MASS = RHO * 4.0 / 3.0 * math.pi * R**3


def pull(tmp_path: Path, preamble: str = "", **variables: object) -> dict[str, np.ndarray]:
    run_deck("pair_pull.in", tmp_path, variables, preamble=preamble)
    return read_table(tmp_path / "pull.txt")


def test_pull_breaks_at_normal_strength_once(liggghts: Path, tmp_path: Path) -> None:
    t = pull(tmp_path)
    # largest tensile force on the held sphere equals R_NB (within 2 %)
    assert t["fx"].max() == pytest.approx(RNB, rel=0.02)
    # the bond broke exactly once: one per atom, by tension, none intact after
    assert t["bmax"][-1] == 1 and t["bmin"][-1] == 1
    assert t["broken"][-1] == 2 and t["tension"][-1] == 2 and t["shear"][-1] == 0
    assert t["intact"][0] == 2 and t["intact"][-1] == 0
    # once apart the force is zero
    after = t["step"] > t["step"][np.argmax(t["fx"])] + 200
    assert np.all(t["fx"][after] == 0.0)
    # before the break the bond is a linear spring: F = K_N * gap
    before = (t["gap"] > 0) & (t["fx"] > 0)
    assert np.allclose(t["fx"][before], KN * t["gap"][before], rtol=1e-6)


def test_a_bond_between_two_types_takes_the_pairs_coefficients(liggghts: Path, tmp_path: Path) -> None:
    """Atom 2 of type 2, every 1-2 coefficient twice the 1-1 (and 2-2) one: the bond is the 1-2
    spring, F = 2 K_N gap, and breaks at 2 R_NB; a 1-1 or 2-2 entry would give K_N and R_NB."""
    t = pull(tmp_path, type2=2, cross=2.0)
    before = (t["gap"] > 0) & (t["fx"] > 0)
    assert before.sum() > 20
    assert np.allclose(t["fx"][before], 2.0 * KN * t["gap"][before], rtol=1e-6)
    assert t["fx"].max() == pytest.approx(2.0 * RNB, rel=0.02)
    assert t["broken"][-1] == 2 and t["tension"][-1] == 2


@pytest.mark.parametrize("formation", [True, False])
def test_rest_length_at_formation_or_at_contact(liggghts: Path, tmp_path: Path, formation: bool) -> None:
    """Formed 10 um apart (bondGap 0.05): with bondReferenceFormation on the rest length is the
    distance at formation (no force until pulled further), off it is r_i + r_j (the bond starts
    in tension, K_N times 10 um)."""
    d0 = 2 * R + 10e-6
    word = "on" if formation else "off"
    t = pull(tmp_path, d0=d0, pair_extra=f"bondGap 0.05 bondReferenceFormation {word}")
    rest = d0 - 2 * R if formation else 0.0
    before = t["intact"] == 2
    assert before.sum() > 20
    assert np.allclose(t["fx"][before], KN * (t["gap"][before] - rest), rtol=1e-6, atol=1e-9)


@pytest.mark.parametrize("factor", [0.12, 0.015])
def test_temperature_factor_scales_breaking_force(liggghts: Path, tmp_path: Path, factor: float) -> None:
    # the breaking stretch R_NB/K_N does not depend on the factor: same pulling
    t = pull(tmp_path, F=factor)
    assert t["fx"].max() == pytest.approx(factor * RNB, rel=0.02)
    assert t["broken"][-1] == 2


def test_temperature_factor_from_equal_style_variable(liggghts: Path, tmp_path: Path) -> None:
    # the factor as v_name: 0.05 set by an equal-style variable, evaluated every step
    t = pull(tmp_path, preamble="variable fvar equal 0.05", F="v_fvar")
    assert t["fx"].max() == pytest.approx(0.05 * RNB, rel=0.02)


# sheared under F_N = 2 N with mu 0.5: the friction term mu F_N (1 N) is 38 % of the
# limit mu F_N + R_TB = 2.6 N, so a term of half its size (2.1 N) is 19 % off, far outside
# the 2 % tolerance (with the paper's mu 0.04 and 1 N it would be 2.4 % of the limit)
SHEAR_MU, SHEAR_OVERLAP = 0.5, 2.5e-5


def test_shear_breaks_at_mu_fn_plus_rtb_then_slides(liggghts: Path, tmp_path: Path) -> None:
    run_deck("pair_shear.in", tmp_path, {"mu": SHEAR_MU, "d0": 2 * R - SHEAR_OVERLAP, "steps": 120000})
    t = read_table(tmp_path / "shear.txt")
    fn = -t["fn"]  # compressive normal force on the frozen sphere (2 N)
    assert fn[0] == pytest.approx(KN * SHEAR_OVERLAP, rel=1e-6)
    i = int(np.argmax(np.abs(t["ft"])))
    assert SHEAR_MU * fn[i] > 0.35 * (SHEAR_MU * fn[i] + RTB), "the friction term must be large enough to be seen"
    assert abs(t["ft"][i]) == pytest.approx(SHEAR_MU * fn[i] + RTB, rel=0.02)
    assert t["shear"][-1] == 2 and t["tension"][-1] == 0
    # after the break: Coulomb sliding at mu F_N
    assert np.allclose(np.abs(t["ft"][-20:]), SHEAR_MU * fn[-20:], rtol=1e-3)


def test_shear_yield_slips_back_to_mu_fn_and_keeps_the_bond(liggghts: Path, tmp_path: Path) -> None:
    """bondShearYield on (eq. 5 read literally): at mu F_N + R_TB the bonded pair slips back
    to F_T = mu F_N, the bond holds and loads again: a saw-tooth, no break."""
    run_deck("pair_shear.in", tmp_path, {"mu": SHEAR_MU, "pair_extra": "bondShearYield on", "steps": 240000})
    t = read_table(tmp_path / "shear.txt")
    fn, ft = -t["fn"], np.abs(t["ft"])
    assert ft.max() == pytest.approx(SHEAR_MU * fn[0] + RTB, rel=0.02)
    assert t["broken"].max() == 0 and np.all(t["intact"] == 2)
    drops = np.where(ft[1:] < 0.5 * ft[:-1])[0]
    assert len(drops) >= 2, "expected repeated slips"
    # right after a slip the spring holds mu F_N (0.5 N with mu 0.5, F_N 1 N), plus what it
    # gained in one output interval (K_T v 100 dt = 0.006 N): a slip to 0 would leave 0.006 N
    for k in drops:
        assert ft[k + 1] == pytest.approx(SHEAR_MU * fn[k + 1], abs=0.02)
    # and it loads again up to the same peak
    assert ft[drops[0] + 1 :].max() == pytest.approx(SHEAR_MU * fn[0] + RTB, rel=0.02)


def test_unbonded_pair_never_pulls(liggghts: Path, tmp_path: Path) -> None:
    # atoms of different agglomerates start touching (2.5e-6 m overlap), then are pulled
    t = pull(tmp_path, agg2=2, d0=2 * R - 2.5e-6, steps=5000)
    assert t["fx"].min() < 0  # they did push while overlapping
    assert t["fx"].max() <= 0.0  # and never pulled
    assert t["intact"].max() == 0 and t["broken"][-1] == 0


@pytest.mark.parametrize("heal, reforms", [("off", False), ("on", True)])
def test_broken_bond_does_not_reform(liggghts: Path, tmp_path: Path, heal: str, reforms: bool) -> None:
    run_deck("pair_cycle.in", tmp_path, {"pair_extra": f"bondFormUntil 1000000000 bondHealing {heal}"})
    t = read_table(tmp_path / "cycle.txt")
    leg1, leg2, leg3 = (t["step"] <= 30000), (t["step"] > 30000) & (t["step"] <= 65000), t["step"] > 65000
    assert t["fx"][leg1].max() == pytest.approx(RNB, rel=0.02)
    assert t["fx"][leg2].min() < -0.3  # pushed back into contact (5e-6 m overlap)
    if reforms:
        assert t["fx"][leg3].max() == pytest.approx(RNB, rel=0.02)
    else:
        assert t["fx"][leg3].max() <= 0.0  # no tension: the bond stayed broken
        assert t["intact"][leg3].max() == 0 and t["broken"][-1] == 2


def test_undamped_oscillation_period_and_energy(liggghts: Path, tmp_path: Path) -> None:
    run_deck("pair_oscillate.in", tmp_path, {"steps": 25000})
    t = read_table(tmp_path / "osc.txt")
    gap, dt = t["gap"], 1.0e-7
    up = np.where((gap[:-1] < 0) & (gap[1:] >= 0))[0]
    # linear interpolation of the upward zero crossings
    tc = (up + (-gap[up]) / (gap[up + 1] - gap[up])) * dt
    periods = np.diff(tc)
    assert len(periods) >= 100
    expected = 2 * math.pi * math.sqrt(MASS / 2 / KN)
    assert periods.mean() == pytest.approx(expected, rel=0.01)
    energy = t["ke"] + 0.5 * KN * gap**2
    assert energy[0] == pytest.approx(0.5 * KN * 1.0e-5**2, rel=1e-3)
    assert (energy.max() - energy.min()) / energy[0] < 1e-3


def test_bonded_pair_resists_rolling_unbonded_does_not(liggghts: Path, tmp_path: Path) -> None:
    run_deck("pair_rotate.in", tmp_path / "bonded", {"agg2": 1})
    run_deck("pair_rotate.in", tmp_path / "free", {"agg2": 2})
    b = read_table(tmp_path / "bonded" / "rot.txt")
    f = read_table(tmp_path / "free" / "rot.txt")
    assert b["intact2"][0] == 1 and f["intact2"][0] == 0
    # unbonded, frictionless: nothing acts on the spin
    assert np.allclose(f["wz"], 10.0, rtol=1e-12)
    # bonded: the relative rotation is driven back and reverses
    assert b["wz"].min() < -5.0


def rolling_period(tmp_path: Path, factor: float = 1.0) -> float:
    """Counter-rotating bonded pair (omega_z +10 and -10 rad/s): the contact points do not slide
    (equal radii), so only the rolling spring acts on the relative rotation theta:
    I theta'' = -2 k_roll theta, I = 0.4 m r^2, k_roll = 0.25 f K_N r^2."""
    steps = int(3000 / math.sqrt(factor))
    run_deck("pair_rotate.in", tmp_path, {"wz": 10.0, "w1z": -10.0, "steps": steps, "F": factor})
    w = read_table(tmp_path / "rot.txt")["wz"]
    down = np.where((w[:-1] > 0) & (w[1:] <= 0))[0]
    tc = (down + w[down] / (w[down] - w[down + 1])) * 10 * 1.0e-7  # printed every 10 steps
    assert len(tc) >= 5
    return float(np.diff(tc).mean())


def test_rolling_period(liggghts: Path, tmp_path: Path) -> None:
    expected = 2 * math.pi * math.sqrt(0.4 * MASS / (2 * 0.25 * KN))
    assert rolling_period(tmp_path) == pytest.approx(expected, rel=0.01)


def test_tension_breaks_at_rnb_not_rtb(liggghts: Path, tmp_path: Path) -> None:
    """R_TB twice R_NB: the tensile break still comes at R_NB (Table 1 has R_NB = R_TB)."""
    t = pull(tmp_path, RTB=2 * RNB)
    assert t["fx"].max() == pytest.approx(RNB, rel=0.02)
    assert t["tension"][-1] == 2


def test_compression_beyond_rnb_breaks_no_bond(liggghts: Path, tmp_path: Path) -> None:
    """Pushed to twice the overlap whose force is R_NB: R_NB bounds tension only (eq. 4); the
    pair is a linear spring all along, and no bond breaks (peers' complaint: bonds broken in
    compaction)."""
    t = pull(tmp_path, v=-0.01, steps=40000)
    assert -t["fx"].min() == pytest.approx(2 * RNB, rel=0.05)
    assert t["broken"][-1] == 0 and t["intact"][-1] == 2
    pushed = t["gap"] < 0
    assert np.allclose(t["fx"][pushed], KN * t["gap"][pushed], rtol=1e-6)


def test_twisting_period(liggghts: Path, tmp_path: Path) -> None:
    run_deck("pair_rotate.in", tmp_path, {"wx": 10.0, "wz": 0.0, "steps": 4000})
    t = read_table(tmp_path / "rot.txt")
    w = t["wx"]
    down = np.where((w[:-1] > 0) & (w[1:] <= 0))[0]
    tc = (down + w[down] / (w[down] - w[down + 1])) * 10 * 1.0e-7  # printed every 10 steps
    # k_twist = 0.5 K_T r^2 against the relative inertia I/2 = 0.2 m r^2
    expected = 2 * math.pi * math.sqrt(0.2 * MASS / (0.5 * KT))
    assert np.diff(tc).mean() == pytest.approx(expected, rel=0.01)
