"""Kill a deck's LIGGGHTS process from inside the deck, deterministically: at a chosen label, on
the first run only (``resume`` 0), with SIGKILL (as a node failure: nothing is flushed or
written on the way out). The interrupted-run tests resume what it leaves."""

from __future__ import annotations

from pathlib import Path

# run by the deck through LIGGGHTS' shell command: kill -9 the liggghts process that runs it
KILL_SCRIPT = """p=$PPID
while [ "$p" -gt 1 ]; do
  if [ "$(cat /proc/$p/comm)" = liggghts ]; then kill -9 "$p"; exit 0; fi
  p=$(awk '{print $4}' /proc/$p/stat)
done
exit 1
"""


def kill_at_loop(deck: Path, loop: str | None = None, when: str = "") -> None:
    """Make the deck kill itself when it first reaches the check loop ``loop`` (a label, e.g.
    ``rigid_drag_loop``; default: its first ``*_loop`` label), on a run with ``resume`` 0; ``when``:
    a further condition of the deck's (e.g. ``$(v_t) > $(v_t_final+0.012)``: later in the loop)."""
    lines = deck.read_text().splitlines()
    i = next(
        k
        for k, ln in enumerate(lines)
        if ln.startswith("label") and (ln.split()[1] == loop if loop else ln.split()[1].endswith("_loop"))
    )
    cond = "${resume} == 0" + (f" && {when}" if when else "")
    lines.insert(i + 1, f'if "{cond}" then "shell sh kill_liggghts.sh"')
    deck.write_text("\n".join(lines) + "\n")
    (deck.parent / "kill_liggghts.sh").write_text(KILL_SCRIPT)
