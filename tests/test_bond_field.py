"""A temperature field: one factor per sub-particle (temperatureFactor v_name with an atom-style
variable, or f_name with a per-atom property a coupling sets); a pair takes the harmonic mean
f_ij = 2 f_i f_j / (f_i + f_j) for every coefficient the factor scales (plugin/hooke_bond_field.h).

Two sub-particles of Table 1 (tests/decks/pair_common.in): atom 1 at x = 0, atom 2 at x = 1.1 mm,
the box cut between them on two ranks."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from tests.lmp import RunFailed, atoms_per_rank, read_table, run_deck
from tests.test_bond_damping import GN, ZETA, damping_ratio
from tests.test_bond_pair import KN, RNB

F1, F2 = 1.0, 0.12
F12 = 2 * F1 * F2 / (F1 + F2)  # 0.2143: the bond between them
BY_X = f"variable fx atom (x<5.5e-4)*{F1}+(x>=5.5e-4)*{F2}"  # atom 1 at f1, atom 2 at f2


def pull(tmp_path: Path, preamble: str = "", nprocs: int = 1, **variables: object) -> tuple[dict[str, np.ndarray], str]:
    out = run_deck("pair_pull.in", tmp_path, variables, preamble=preamble, nprocs=nprocs)
    return read_table(tmp_path / "pull.txt"), out


def test_a_uniform_field_is_the_number_bit_for_bit(liggghts: Path, tmp_path: Path) -> None:
    field, _ = pull(tmp_path / "field", preamble="variable fa atom 0.12", F="v_fa")
    number, _ = pull(tmp_path / "number", F=0.12)
    for k in number:
        assert np.array_equal(field[k], number[k]), k


def test_a_bond_across_two_factors_takes_their_harmonic_mean(liggghts: Path, tmp_path: Path) -> None:
    """Atom 1 at f = 1, atom 2 at 0.12: the bond is a spring f_ij K_N and breaks at f_ij R_NB,
    f_ij = 0.2143 (the arithmetic mean would give 0.56, the softer side 0.12)."""
    t, _ = pull(tmp_path, preamble=BY_X, F="v_fx")
    before = (t["gap"] > 0) & (t["fx"] > 0)
    assert before.sum() > 20
    assert np.allclose(t["fx"][before], F12 * KN * t["gap"][before], rtol=1e-6)
    assert t["fx"].max() == pytest.approx(F12 * RNB, rel=0.02)
    assert t["broken"][-1] == 2


def test_a_per_atom_property_gives_the_same_bond(liggghts: Path, tmp_path: Path) -> None:
    """temperatureFactor f_tfac: the property a coupling sets (here by `set`): the same table as the variable."""
    (tmp_path / "prop").mkdir(parents=True)
    (tmp_path / "prop" / "before.in").write_text("fix tfac all property/atom tfac scalar yes yes no 1.0\n")
    (tmp_path / "prop" / "after.in").write_text(
        f"set atom 1 property/atom tfac {F1}\nset atom 2 property/atom tfac {F2}\n"
    )
    prop, _ = pull(tmp_path / "prop", F="f_tfac", before_pair="before.in", after_run0="after.in")
    var, _ = pull(tmp_path / "var", preamble=BY_X, F="v_fx")
    for k in var:
        assert np.array_equal(prop[k], var[k]), k


@pytest.mark.mpi
def test_the_field_reaches_the_other_rank(liggghts: Path, tmp_path: Path) -> None:
    """One atom per rank: each needs its partner's factor (communicated to ghosts), bit for bit."""
    one, _ = pull(tmp_path / "one", preamble=BY_X, F="v_fx")
    two, out = pull(tmp_path / "two", preamble=BY_X, F="v_fx", nprocs=2)
    assert atoms_per_rank(out)[-1] == (1.0, 1, 1)
    for k in one:
        assert np.array_equal(one[k], two[k]), k


def test_a_field_keeps_the_damping_ratio(liggghts: Path, tmp_path: Path) -> None:
    """Dashpots times sqrt(f_ij) against springs times f_ij: zeta 0.05 across two factors too."""
    run_deck(
        "pair_oscillate.in",
        tmp_path,
        {"F": "v_fx", "gn": GN, "steps": 8000, "pair_extra": "bondGap 0.02"},
        preamble=BY_X,
    )
    gap = read_table(tmp_path / "osc.txt")["gap"]
    assert damping_ratio(gap) == pytest.approx(ZETA, rel=0.02)


def test_creep_at_a_field_follows_the_pair_factor(liggghts: Path, tmp_path: Path) -> None:
    """tau = tau0 f_ij^q per pair: a uniform field at 0.12 creeps as the number 0.12, bit for bit."""
    law = {
        "Fpull": 0.75 * 0.12 * RNB,
        "gn": 2.0e5,
        "pair_extra": "bondCreepTime 1e-3 bondCreepYield 0.5 bondCreepExponent -0.5",
    }
    run_deck("pair_creep.in", tmp_path / "field", {**law, "F": "v_fa"}, preamble="variable fa atom 0.12")
    run_deck("pair_creep.in", tmp_path / "number", {**law, "F": 0.12})
    field, number = read_table(tmp_path / "field" / "creep.txt"), read_table(tmp_path / "number" / "creep.txt")
    assert np.array_equal(field["gap"], number["gap"])
    assert field["gap"][-1] > field["gap"][40] * 1.001, "it crept"


def test_creep_across_two_factors_takes_the_pairs(liggghts: Path, tmp_path: Path) -> None:
    """Atom 1 at f = 1, atom 2 at 0.12: the bond creeps with tau0 f_ij^q at f_ij = 0.2143, as the
    number f_ij does, not at the field's largest factor (1: tau half as long, here q = -0.5)."""
    law = {
        "Fpull": 0.75 * F12 * RNB,
        "gn": 2.0e5,
        "pair_extra": "bondCreepTime 1e-3 bondCreepYield 0.5 bondCreepExponent -0.5",
    }
    run_deck("pair_creep.in", tmp_path / "field", {**law, "F": "v_fx"}, preamble=BY_X)
    run_deck("pair_creep.in", tmp_path / "number", {**law, "F": F12})
    field, number = read_table(tmp_path / "field" / "creep.txt"), read_table(tmp_path / "number" / "creep.txt")
    assert field["gap"][-1] > field["gap"][40] * 1.001, "it crept"
    assert np.allclose(field["gap"], number["gap"], rtol=1e-9, atol=0.0)


def test_a_field_value_at_or_below_zero_is_named(liggghts: Path, tmp_path: Path) -> None:
    with pytest.raises(RunFailed) as err:
        run_deck("pair_pull.in", tmp_path, {"F": "v_fz", "steps": 10}, preamble="variable fz atom (x<5.5e-4)*1.0")
    assert "temperatureFactor v_fz = 0 for atom 2" in err.value.output


def test_a_missing_property_is_named(liggghts: Path, tmp_path: Path) -> None:
    with pytest.raises(RunFailed) as err:
        run_deck("pair_pull.in", tmp_path, {"F": "f_nosuch", "steps": 10})
    assert "temperatureFactor f_nosuch: no per-atom property 'nosuch'" in err.value.output
