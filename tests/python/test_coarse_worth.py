"""benchmarks/coarse_worth.py: the table of a set over seeds (each seed's numbers in its units,
the mean and the sample standard deviation, the runs not steady named)."""

from __future__ import annotations

import importlib.util

from spdem.checkout import ROOT

# from the checkout (SPDEM_ROOT), so that scripts/mutate.py's shadow checkout is the one tested
_SPEC = importlib.util.spec_from_file_location("coarse_worth", ROOT / "benchmarks" / "coarse_worth.py")
coarse_worth = importlib.util.module_from_spec(_SPEC)
_SPEC.loader.exec_module(coarse_worth)


def _row(seed: int, tmax: float, bed: float, final: float, steady: bool = True) -> dict:
    specimens = dict(
        tensile_max=tmax,
        tensile_strain_at_max=0.03,
        tensile_yield=1.4e5,
        tensile_elongation=0.06,
        compression_plateau=5.5e5,
        compression_whole=1.0,
    )
    return dict(
        seed=seed,
        specimens=specimens,
        specimens_cpu=10.0,
        bed=dict(porosity=bed),
        bed_cpu=200.0,
        ramp_cpu=20.0,
        loads={"1.4": dict(final=final, steady=steady, cpu=30.0)},
    )


def test_the_table_gives_each_seed_and_the_mean_with_the_sample_deviation() -> None:
    rows = [_row(1, 3.0e5, 0.40, 0.36), _row(2, 5.0e5, 0.42, 0.38, steady=False)]
    text = coarse_worth.table(rows, "reduced5", 35.0, [1.4], "cmd")
    lines = [ln for ln in text.splitlines() if ln.startswith("| ")]
    head, seed1, seed2, mean = lines
    assert "35 C 1.4 kPa final" in head
    cells = [c.strip() for c in seed1.strip("|").split("|")]
    assert cells[:3] == ["1", "300", "3.00"]  # kPa, %
    assert cells[7:9] == ["0.4000", "0.3600"]
    assert cells[-4:] == ["10", "200", "20", "30"]  # CPU s
    # mean 400 kPa, sample deviation 141 (the population's would be 100)
    assert mean.split("|")[2].strip() == "400 +- 141"
    assert "0.4100 +- 0.0141" in mean
    assert "Not steady at the end: seed 2 1.4 kPa." in text
