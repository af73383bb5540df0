"""Every shipped set's ``made_by`` that is a command is one the toolkit's command line accepts
as written (a renamed flag left in a set's header fails a user who copies it)."""

from __future__ import annotations

import shlex

import pytest

from spdem.checkout import SETS_DIR
from spdem.commands.scenes import build_parser
from spdem.scenes.sets import load_set

COMMAND = "python -m spdem.scenes "
SETS = sorted(p.stem for p in SETS_DIR.glob("*.toml"))


@pytest.mark.parametrize("name", SETS)
def test_a_sets_command_parses(name: str) -> None:
    made_by = str(load_set(name).meta.get("made_by", ""))
    if not made_by.startswith(COMMAND):
        pytest.skip(f"{name} was made by hand")
    args = build_parser().parse_args(shlex.split(made_by[len(COMMAND) :]))
    assert args.fitted_set == name


def test_a_renamed_flag_is_refused() -> None:
    with pytest.raises(SystemExit):
        build_parser().parse_args(shlex.split("calibrate --set-out reduced5 --resolution 5"))
