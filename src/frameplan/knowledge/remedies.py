"""Remedies for a state a desire complains of, read from ``remedies.tsv``.

"The cup is dirty" is a desire no help entry may name, yet what it wants is plain: the cup
clean. A remedy maps the state word to a command that undoes it ("clean the cup"); the
planner plans that command when the desire has no help entry of its own (Algorithm 2's
help table first, always). The pairs are conventions of English, not of a world, so they
are data.
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

from frameplan.knowledge.importers._lines import fail, tsv_rows

THING = "{thing}"
_SHAPE = "state word<TAB>command with {thing}"
_WORD = re.compile(r"[a-z]+\Z")


@dataclass(frozen=True)
class Remedy:
    state: str  # the state complained of: "dirty"
    command: str  # with {thing}: "clean {thing}"
    line: int = 0

    def for_thing(self, thing: str) -> str:
        return self.command.replace(THING, thing)


@dataclass(frozen=True)
class Remedies:
    by_state: dict[str, Remedy]
    path: str = ""

    def of(self, state: str) -> Remedy | None:
        return self.by_state.get(state.lower())


def remedies_path() -> Path:
    return Path(str(resources.files("frameplan.knowledge.data").joinpath("remedies.tsv")))


def load_remedies(path: str | os.PathLike[str] | None = None) -> Remedies:
    """The file's remedies; a malformed row is an error naming file and line."""
    path = Path(path) if path is not None else remedies_path()
    found: dict[str, Remedy] = {}
    for number, (state, command) in tsv_rows(path, (2, 2), _SHAPE):
        if not _WORD.match(state):
            fail(path, number, f"state {state!r} is not one lowercase word")
        if state in found:
            fail(path, number, f"state {state!r} has a remedy already (line "
                               f"{found[state].line})")
        if command.count(THING) != 1 or "{" in command.replace(THING, "") \
                or "}" in command.replace(THING, ""):
            fail(path, number, f"command {command!r} must name {THING} once, and nothing "
                               "else in braces")
        found[state] = Remedy(state, command, number)
    return Remedies(found, str(path))
