"""What the benchmark scripts share: the CPU time of the LIGGGHTS processes a script ran, and a
mean with its sample standard deviation as a table cell."""

from __future__ import annotations

import math
import resource


def cpu_children() -> float:
    """User + system seconds of the finished child processes (each LIGGGHTS run) so far."""
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def mean_sd(xs: list[float | None], fmt: str, sd_fmt: str | None = None) -> str:
    """``mean +- sd`` (sample standard deviation) of the finite values; the mean alone for one
    value, ``-`` for none. ``sd_fmt``: the deviation's format (default ``fmt``)."""
    v = [x for x in xs if x is not None and math.isfinite(x)]
    if not v:
        return "-"
    m = sum(v) / len(v)
    if len(v) == 1:
        return format(m, fmt)
    sd = math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1))
    return f"{format(m, fmt)} +- {format(sd, sd_fmt or fmt)}"
