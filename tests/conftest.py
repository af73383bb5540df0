"""Shared fixtures: the LIGGGHTS binary must exist (make test builds it first)."""
from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))
from lmp import LIGGGHTS  # noqa: E402


def pytest_configure(config: pytest.Config) -> None:
    config.addinivalue_line("markers", "slow: over about 10 s each on the 2-core machine (make test-fast deselects them, make test-slow runs only them)")
    config.addinivalue_line("markers", "mpi: runs with 2 MPI ranks")


@pytest.fixture(scope="session")
def liggghts() -> Path:
    if not LIGGGHTS.exists():
        pytest.fail(f"{LIGGGHTS} is missing: run 'make liggghts' (make test does it)")
    return LIGGGHTS
