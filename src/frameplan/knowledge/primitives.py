"""Which frame instances a primitive action of the robot carries out directly.

The paper's GeneratePlans first asks whether the frame *is* a robot skill ("pick up toys
from the floor" is the primitive ``pick_up``). That mapping is data,
``data/primitives.tsv`` (format in docs/formats.md): the verbs that name each action, the
frames whose lexical units are its synonyms in FrameNet, which frame element fills which
action parameter, and which elements only locate the objects.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from functools import cached_property
from importlib import resources
from pathlib import Path

from frameplan.knowledge.action_model import robots_directory
from frameplan.knowledge.importers._lines import fail, tsv_rows
from frameplan.knowledge.lexicon import Lexicon
from frameplan.knowledge.reframenet import normalise_lu

_SHAPE = "action<TAB>own lexical units<TAB>synonym frames<TAB>parameters[<TAB>locating elements]"


@dataclass(frozen=True)
class SynonymFrame:
    """A frame whose lexical units name the action (all of them, or only ``units``)."""

    frame: str
    units: tuple[str, ...] = ()  # empty: every lexical unit of the frame

    def admits(self, frame: str, lu: str) -> bool:
        return frame == self.frame and (not self.units or normalise_lu(lu) in self.units)


@dataclass(frozen=True)
class PrimitiveVerb:
    """One action's words, frames and how frame elements become its arguments."""

    action: str
    own_units: tuple[str, ...]
    frames: tuple[SynonymFrame, ...]
    parameters: tuple[tuple[str, tuple[str, ...]], ...]  # (?param, elements that may fill it)
    locating: tuple[str, ...] = ()
    line: int = 0

    @property
    def elements(self) -> frozenset[str]:
        """Every element the action reads: its parameters' and the locating ones."""
        return frozenset(e for _, names in self.parameters for e in names) | set(self.locating)

    def named_by(self, frame: str, lu: str, *, synonyms: bool) -> bool:
        """Whether a frame instance (``frame``, ``lu``) evokes the action: by one of its own
        verbs, or, with ``synonyms``, by a lexical unit of a synonym frame."""
        lu = normalise_lu(lu)
        if lu in self.own_units and any(f.frame == frame for f in self.frames):
            return True
        return synonyms and any(f.admits(frame, lu) for f in self.frames)


@dataclass(frozen=True)
class PrimitiveTable:
    verbs: tuple[PrimitiveVerb, ...]
    path: str = ""

    def for_frame(self, frame: str) -> tuple[PrimitiveVerb, ...]:
        return self._by_frame.get(frame, ())

    @cached_property
    def _by_frame(self) -> dict[str, tuple[PrimitiveVerb, ...]]:  # asked for every step
        out: dict[str, list[PrimitiveVerb]] = {}
        for v in self.verbs:
            for frame in dict.fromkeys(f.frame for f in v.frames):
                out.setdefault(frame, []).append(v)
        return {f: tuple(vs) for f, vs in out.items()}


def primitives_path() -> Path:
    return Path(str(resources.files("frameplan.knowledge.data").joinpath("primitives.tsv")))


def load_primitives(path: str | os.PathLike[str] | None = None,
                    lexicon: Lexicon | None = None) -> PrimitiveTable:
    """Read the table; with ``lexicon``, frame and element names are checked against FrameNet."""
    path = Path(path) if path is not None else primitives_path()
    verbs = []
    for number, row in tsv_rows(path, (4, 5), _SHAPE):
        action, own, frames, params = row[:4]
        locating = tuple(_items(row[4])) if len(row) == 5 else ()
        parsed_frames = tuple(_frame(text, path, number) for text in _items(frames))
        parameters = []
        for item in ([] if params.strip() == "-" else params.split()):
            name, eq, elements = item.partition("=")
            if not (eq and name.startswith("?") and len(name) > 1 and elements):
                fail(path, number, f"parameter {item!r} is not ?param=Element[|Element]")
            parameters.append((name, tuple(elements.split("|"))))
        verb = PrimitiveVerb(action, tuple(normalise_lu(u) for u in _items(own)),
                             parsed_frames, tuple(parameters), locating, number)
        if lexicon is not None:
            _check(verb, lexicon, path)
        verbs.append(verb)
    return PrimitiveTable(tuple(verbs), str(path))


def robot_primitives(robot, lexicon: Lexicon | None = None) -> PrimitiveTable:
    """The shared primitives table, plus the robot's own (``robots/NAME.primitives.tsv``)
    when it ships one: a robot with its own action names says which frames they do."""
    table = load_primitives(lexicon=lexicon)
    own = robots_directory() / f"{robot.name}.primitives.tsv"
    if own.is_file():
        extra = load_primitives(own, lexicon=lexicon)
        table = PrimitiveTable((*table.verbs, *extra.verbs), table.path)
    return table


def _items(text: str) -> list[str]:
    return [t.strip() for t in text.split(",") if t.strip()]


def _frame(text: str, path: Path, line: int) -> SynonymFrame:
    name, paren, rest = text.partition("(")
    if not paren:
        return SynonymFrame(name.strip())
    if not rest.endswith(")"):
        fail(path, line, f"{text!r}: write Frame or Frame(lu|lu)")
    return SynonymFrame(name.strip(), tuple(normalise_lu(u.strip())
                                           for u in rest[:-1].split("|") if u.strip()))


def _check(verb: PrimitiveVerb, lexicon: Lexicon, path: Path) -> None:
    names: set[str] = set()
    for sf in verb.frames:
        if sf.frame not in lexicon.frames:
            fail(path, verb.line, f"unknown FrameNet frame {sf.frame!r}")
        names |= {fe.name for fe in lexicon.frames[sf.frame].elements}
    missing = sorted(verb.elements - names)
    if missing:
        fail(path, verb.line, f"{', '.join(missing)} is not an element of "
                              f"{', '.join(f.frame for f in verb.frames)}")
