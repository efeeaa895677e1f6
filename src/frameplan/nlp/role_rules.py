"""Role rules as data: (frame, grammatical relation[, class]) → frame element.

The paper's Table 3 is the seed (dobj→Theme, prep_in→Goal, prep_from→Source); the file
``data/role_rules.tsv`` holds the hand-written rules, ``data/role_rules.learned.tsv``
those counted from the in-domain train split and ``data/role_rules.framenet.tsv`` those
counted from FrameNet's training annotations, both by ``tools/role_rules.py``. A frame's own
rules are tried before the '*' rules (see ``RoleRules.candidates`` for the order).
"""

from __future__ import annotations

import os
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

from frameplan.knowledge.importers._lines import fail, numbered_lines

RULES_FILE = "role_rules.tsv"
LEARNED_FILE = "role_rules.learned.tsv"
FRAMENET_FILE = "role_rules.framenet.tsv"


@dataclass(frozen=True)
class RoleRule:
    frame: str  # a frame name or "*"
    relation: str
    element: str
    cls: str | None = None  # the filler must be of this taxonomy class
    origin: str = "manual"  # manual, learned(count) or framenet(count)
    count: int = 0

    @property
    def learned(self) -> bool:
        return self.origin.startswith(("learned", "framenet"))

    @property
    def from_framenet(self) -> bool:
        return self.origin.startswith("framenet")

    @property
    def name(self) -> str:
        return f"{self.origin}:{self.frame}:{self.relation}->{self.element}"


def data_path(name: str) -> Path:
    return Path(str(resources.files("frameplan.nlp") / "data" / name))


def read_rules(path: str | os.PathLike[str], origin: str = "manual") -> list[RoleRule]:
    """Rules of one TSV file; a malformed line (or one that is not UTF-8) is an error
    naming file and line."""
    path = Path(path)
    rules: list[RoleRule] = []
    for number, line in numbered_lines(path):
        if not line.strip() or line.startswith("#"):
            continue
        fields = line.rstrip("\t").split("\t")
        if len(fields) not in (3, 4) or not all(f.strip() for f in fields):
            fail(path, number, "expected frames<TAB>relations<TAB>element[<TAB>class|count]")
        frame, relations, element = (f.strip() for f in fields[:3])
        extra = fields[3].strip() if len(fields) == 4 else None
        tag = origin if extra is None or not extra.isdigit() else f"{origin}({extra})"
        cls = extra if extra is not None and not extra.isdigit() else None
        count = int(extra) if extra is not None and extra.isdigit() else 0
        rules += [RoleRule(f, r, element, cls, tag, count)
                  for f in frame.split("|") for r in relations.split("|")]
    return rules


class RoleRules:
    """Lookup of the elements a relation may fill in a frame, best rule first."""

    def __init__(self, rules: Iterable[RoleRule]) -> None:
        self._by_frame: dict[tuple[str, str], list[RoleRule]] = {}
        for rule in rules:
            self._by_frame.setdefault((rule.frame, rule.relation), []).append(rule)

    @classmethod
    def load(cls, paths: Sequence[str | os.PathLike[str]] | None = None) -> RoleRules:
        if paths is None:
            rules = read_rules(data_path(RULES_FILE))
            for name, origin in ((LEARNED_FILE, "learned"), (FRAMENET_FILE, "framenet")):
                learned = data_path(name)
                if learned.is_file():
                    rules += read_rules(learned, origin)
            return cls(rules)
        return cls(rule for p in paths for rule in read_rules(p))

    def candidates(self, frame: str, relation: str, elements: frozenset[str],
                   lu: str | None = None) -> list[RoleRule]:
        """Rules for ``relation`` in ``frame`` whose element the frame has, in priority order:
        rules of the frame's lexical unit ``lu`` ("Emptying:clean up.v": what is cleaned up
        is the Theme, what is washed the Source), the frame's hand-written rules, those
        learned from the in-domain corpus (most frequent first), the hand-written '*'
        rules, the frame's rules learned from FrameNet, then the learned '*' rules. So
        frameplan's own conventions win, and FrameNet fills what they do not say."""
        own = self._by_frame.get((frame, relation), [])
        if lu is not None:
            own = self._by_frame.get((f"{frame}:{lu}", relation), []) + own
        generic = self._by_frame.get(("*", relation), [])
        ordered = ([r for r in own if not r.learned]
                   + sorted((r for r in own if r.learned and not r.from_framenet),
                            key=lambda r: -r.count)
                   + [r for r in generic if not r.learned]
                   + sorted((r for r in own if r.from_framenet), key=lambda r: -r.count)
                   + sorted((r for r in generic if r.learned), key=lambda r: -r.count))
        return [r for r in ordered if r.element in elements]
