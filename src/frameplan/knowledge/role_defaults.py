"""Defaults for frame elements an instruction leaves unsaid, read from ``role_defaults.tsv``.

"Bring the coke" means to the speaker; "take the coke" means from where it is; "wait"
means where the robot is. These are
conventions of the frames, not of a world, so they are data; grounding applies them.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

from frameplan.knowledge.importers._lines import fail, tsv_rows
from frameplan.knowledge.lexicon import Lexicon
from frameplan.knowledge.logic import IDENTIFIER

USER_DEFAULT = "user"
HERE_DEFAULT = "here"
ANY_DEFAULT = "any"  # the planner chooses; no earlier mention fills it
HOLDER_PREFIX = "holder:"
HOME_PREFIX = "home:"
BACK_PREFIX = "back:"
THING_PREFIX = "thing:"
SAME_PREFIX = "same:"
_PREFIXES = (HOLDER_PREFIX, HOME_PREFIX, BACK_PREFIX, THING_PREFIX, SAME_PREFIX)
_KINDS = "user, here, any, holder:Element, home:Element, back:Element, same:Element or thing:word"
_SHAPE = f"frame or meta-task<TAB>element<TAB>default ({_KINDS})"


@dataclass(frozen=True)
class RoleDefault:
    frame: str  # a frame name, a meta-task name (verb-Frame) or "*"
    element: str
    default: str  # user, here, any, "holder:Element", "home:Element", "back:Element",
    # "same:Element" or "thing:word"

    def _after(self, prefix: str) -> str | None:
        return self.default.removeprefix(prefix) if self.default.startswith(prefix) else None

    @property
    def thing(self) -> str | None:
        """The word of a thing default ("thing:water": fill the jug with water), or None."""
        return self._after(THING_PREFIX)

    @property
    def same_as(self) -> str | None:
        """The element whose entity the default is ("pour the juice into the glass": what
        is poured from is the juice), or None."""
        return self._after(SAME_PREFIX)

    @property
    def reads(self) -> str | None:
        """The element whose entity a holder or same default is taken from (unsaid, the
        default gives nothing), or None."""
        return self.holder_of or self.same_as

    @property
    def holder_of(self) -> str | None:
        """The element whose entity's holder is the default, or None."""
        return self._after(HOLDER_PREFIX)

    @property
    def home_of(self) -> str | None:
        """The element whose entity's home (where the world keeps it) is the default."""
        return self._after(HOME_PREFIX)

    @property
    def back_of(self) -> str | None:
        """The element whose entity goes back: to its home, else where it was when the
        instruction began ("put the watering jug back")."""
        return self._after(BACK_PREFIX)

    @property
    def placed(self) -> str | None:
        """The element of a home or back default (whose entity is put somewhere)."""
        return self.home_of or self.back_of


@dataclass(frozen=True)
class RoleDefaults:
    entries: tuple[RoleDefault, ...]

    def for_frame(self, frame: str, meta_task: str | None = None) -> dict[str, RoleDefault]:
        """element → default for ``frame`` (and the meta-task of its lexical unit): the
        meta-task's lines over the frame's over the ``*`` lines ("put away" puts a thing
        where it is kept; other Placing verbs need the place said)."""
        out = {d.element: d for d in self.entries if d.frame == "*"}
        out.update({d.element: d for d in self.entries if d.frame == frame})
        if meta_task is not None:
            out.update({d.element: d for d in self.entries if d.frame == meta_task})
        return out

    def of_unit(self, meta_task: str) -> frozenset[str]:
        """The elements a lexical unit's own lines give defaults for that hold whatever
        the entities: what the verb means when they are unsaid ("put it down": here),
        which no earlier mention overrides. A home or back default is not among them: a
        thing kept nowhere goes where the instructions before said."""
        return frozenset(d.element for d in self.entries
                         if d.frame == meta_task and d.placed is None)


def role_defaults_path() -> Path:
    return Path(str(resources.files("frameplan.knowledge.data").joinpath("role_defaults.tsv")))


def load_role_defaults(path: str | os.PathLike[str] | None = None,
                       lexicon: Lexicon | None = None) -> RoleDefaults:
    path = Path(path) if path is not None else role_defaults_path()
    entries = []
    for number, (frame, element, default) in tsv_rows(path, (3, 3), _SHAPE):
        if default not in (USER_DEFAULT, HERE_DEFAULT, ANY_DEFAULT) and not any(
                default.startswith(p) and len(default) > len(p) for p in _PREFIXES):
            fail(path, number, f"default {default!r} is not {_KINDS}")
        if default.startswith(THING_PREFIX) and not IDENTIFIER.match(
                default[len(THING_PREFIX):]):  # a word, or an id or class noun
            fail(path, number, f"default {default!r}: a thing is a word or a class noun, "
                               "thing:water or thing:trash_can")
        if lexicon is not None and frame != "*":
            name = frame.rpartition("-")[2]  # a meta-task is named verb-Frame
            if name not in lexicon.frames:
                fail(path, number, f"unknown FrameNet frame {name!r}")
            names = {fe.name for fe in lexicon.frames[name].elements}
            entry = RoleDefault(frame, element, default)
            for fe in (element, entry.reads or entry.placed):
                if fe is not None and fe not in names:
                    fail(path, number, f"{fe} is not an element of {name}")
        entries.append(RoleDefault(frame, element, default))
    return RoleDefaults(tuple(entries))
