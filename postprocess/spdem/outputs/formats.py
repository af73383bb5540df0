"""How the reports and the summary print a number with its unit (one format for each unit)."""

from __future__ import annotations


def format_value(value: float | None, unit: str) -> str:
    """A number for the table: Pa as ``1.40e+05 Pa``, percent as ``3.00 %``, else 4 digits."""
    if value is None:
        return "n/a"
    if unit == "Pa":
        return f"{value:.3g} Pa" if abs(value) < 1e3 else f"{value:.2e} Pa"
    if unit == "%":
        return f"{value:.2f} %"
    return f"{value:.4g}"
