"""The FrameNet lexicon frameplan needs at run time, cached in one compact file.

NLTK parses FrameNet's XML on demand, which takes tens of seconds for the whole lexicon.
The runtime needs only a small part of it (lexical units and their frames, frame elements
with core and semantic types, frame-to-frame relations), so that part is extracted once into
``<cache>/lexicon-<fingerprint>.json.gz`` and rebuilt whenever the FrameNet copy changes.
"""

from __future__ import annotations

import difflib
import hashlib
import logging
import os
from dataclasses import dataclass, field
from pathlib import Path

from frameplan.errors import UnknownNameError, error
from frameplan.knowledge.cache import read_json_gz, remove_siblings, write_json_gz
from frameplan.knowledge.resources import FRAMENET, Location, locate, open_framenet
from frameplan.paths import cache_dir

log = logging.getLogger(__name__)

#: Bump when the cached layout changes; old cache files are then ignored and removed.
CACHE_FORMAT = 1


@dataclass(frozen=True)
class FrameElement:
    name: str
    core_type: str  # Core, Core-Unexpressed, Peripheral, Extra-Thematic
    sem_type: str | None = None

    @property
    def is_core(self) -> bool:
        return self.core_type.startswith("Core")


@dataclass(frozen=True)
class LexicalUnit:
    """A FrameNet lexical unit: ``take.v`` in frame Bringing is one, in Removing another."""

    id: int
    name: str  # lemma.pos as FrameNet writes it, e.g. "pick up.v"
    frame: str
    status: str = ""

    @property
    def lemma(self) -> str:
        return self.name.rsplit(".", 1)[0]

    @property
    def pos(self) -> str:
        return self.name.rsplit(".", 1)[1] if "." in self.name else ""


@dataclass(frozen=True)
class Frame:
    id: int
    name: str
    elements: tuple[FrameElement, ...]
    lexical_units: tuple[str, ...]
    sem_types: tuple[str, ...] = ()

    def element(self, name: str) -> FrameElement | None:
        return next((fe for fe in self.elements if fe.name == name), None)

    @property
    def core_elements(self) -> tuple[FrameElement, ...]:
        return tuple(fe for fe in self.elements if fe.is_core)


@dataclass(frozen=True)
class FrameRelation:
    """A frame-to-frame relation (Inheritance, Using, Subframe, ...) with its FE mapping."""

    type: str
    parent: str
    child: str
    element_map: tuple[tuple[str, str], ...] = ()


@dataclass(frozen=True)
class Lexicon:
    """Frames, lexical units and relations, with the lookups the NLP and planners need."""

    version: str
    frames: dict[str, Frame]
    lexical_units: tuple[LexicalUnit, ...]
    relations: tuple[FrameRelation, ...]
    _by_lemma: dict[tuple[str, str], tuple[LexicalUnit, ...]] = field(
        init=False, repr=False, compare=False)
    _by_frame: dict[str, tuple[FrameRelation, ...]] = field(
        init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        by_lemma: dict[tuple[str, str], list[LexicalUnit]] = {}
        for lu in self.lexical_units:
            by_lemma.setdefault((lu.lemma.lower(), lu.pos), []).append(lu)
        by_frame: dict[str, list[FrameRelation]] = {}
        for rel in self.relations:
            by_frame.setdefault(rel.parent, []).append(rel)
            by_frame.setdefault(rel.child, []).append(rel)
        object.__setattr__(self, "_by_lemma", {k: tuple(v) for k, v in by_lemma.items()})
        object.__setattr__(self, "_by_frame", {k: tuple(v) for k, v in by_frame.items()})

    def frame(self, name: str) -> Frame:
        """The frame called ``name``; an unknown name raises with the closest known names."""
        try:
            return self.frames[name]
        except KeyError:
            close = difflib.get_close_matches(name, self.frames, n=5)
            raise error(UnknownNameError, "E201", name=name,
                        opts=", ".join(close) or "none") from None

    def units(self, lemma: str, pos: str | None = "v") -> tuple[LexicalUnit, ...]:
        """Lexical units for ``lemma`` (any POS when ``pos`` is None)."""
        lemma = lemma.lower()
        if pos is not None:
            return self._by_lemma.get((lemma, pos), ())
        return tuple(lu for (lem, _), lus in self._by_lemma.items() if lem == lemma for lu in lus)

    def frames_for(self, lemma: str, pos: str | None = "v") -> tuple[str, ...]:
        """Names of the frames that ``lemma`` evokes, in FrameNet's order, without repeats."""
        return tuple(dict.fromkeys(lu.frame for lu in self.units(lemma, pos)))

    def relations_of(self, frame: str, type: str | None = None) -> tuple[FrameRelation, ...]:
        rels = self._by_frame.get(frame, ())
        return tuple(r for r in rels if type is None or r.type == type)

    def count_pos(self, pos: str) -> int:
        return sum(1 for lu in self.lexical_units if lu.pos == pos)

    # -- serialisation -------------------------------------------------------------------

    def to_dict(self) -> dict:
        return {
            "version": self.version,
            "frames": [
                {"id": f.id, "name": f.name, "sem_types": list(f.sem_types),
                 "lus": list(f.lexical_units),
                 "fes": [[fe.name, fe.core_type, fe.sem_type] for fe in f.elements]}
                for f in self.frames.values()
            ],
            "lus": [[lu.id, lu.name, lu.frame, lu.status] for lu in self.lexical_units],
            "relations": [[r.type, r.parent, r.child, [list(m) for m in r.element_map]]
                          for r in self.relations],
        }

    @classmethod
    def from_dict(cls, data: dict) -> Lexicon:
        frames = {
            f["name"]: Frame(
                id=f["id"], name=f["name"], sem_types=tuple(f["sem_types"]),
                lexical_units=tuple(f["lus"]),
                elements=tuple(FrameElement(n, c, s) for n, c, s in f["fes"]))
            for f in data["frames"]
        }
        lus = tuple(LexicalUnit(i, n, fr, st) for i, n, fr, st in data["lus"])
        rels = tuple(FrameRelation(t, p, c, tuple((a, b) for a, b in m))
                     for t, p, c, m in data["relations"])
        return cls(version=data["version"], frames=frames, lexical_units=lus, relations=rels)


def build_lexicon(location: Location) -> Lexicon:
    """Extract the runtime lexicon from FrameNet through NLTK's reader (slow: ~20 s)."""
    fn = open_framenet(location)
    frames: dict[str, Frame] = {}
    lus: list[LexicalUnit] = []
    for fr in fn.frames():
        elements = tuple(
            FrameElement(fe.name, fe.coreType, fe.semType.name if fe.semType else None)
            for fe in sorted(fr.FE.values(), key=lambda fe: fe.ID)
        )
        units = sorted(fr.lexUnit.values(), key=lambda lu: lu.ID)
        frames[fr.name] = Frame(
            id=fr.ID, name=fr.name, elements=elements,
            lexical_units=tuple(lu.name for lu in units),
            sem_types=tuple(st.name for st in fr.semTypes),
        )
        lus.extend(LexicalUnit(lu.ID, lu.name, fr.name, lu.get("status", "")) for lu in units)
    relations = tuple(
        FrameRelation(
            rel.type.name, rel.superFrameName, rel.subFrameName,
            tuple((fer.superFEName, fer.subFEName) for fer in rel.feRelations),
        )
        for rel in fn.frame_relations()
    )
    lus.sort(key=lambda lu: lu.id)
    return Lexicon(version=_release(fn), frames=frames, lexical_units=tuple(lus),
                   relations=relations)


def _release(fn) -> str:
    """The release number FrameNet's README states ("Release 1.7"), or "unknown"."""
    try:
        head = fn.readme()[:400]
    except (OSError, LookupError):
        return "unknown"
    marker = "Release "
    if marker in head:
        return head.split(marker, 1)[1].split()[0].rstrip(".")
    return "unknown"


@dataclass(frozen=True)
class LexiconInfo:
    """How a lexicon was obtained: its source, the cache file, and whether it was rebuilt."""

    location: Location
    cache_path: Path
    built: bool


def cache_path_for(location: Location, directory: Path | None = None) -> Path:
    digest = hashlib.sha256(f"{CACHE_FORMAT}|{location.fingerprint()}".encode()).hexdigest()
    return (directory or cache_dir()) / f"lexicon-{digest[:20]}.json.gz"


def load_lexicon(data_dir: str | os.PathLike[str] | None = None, *,
                 cache: Path | None = None) -> tuple[Lexicon, LexiconInfo]:
    """Load the lexicon from its cache, building the cache first when it is missing or stale."""
    location = locate(FRAMENET, data_dir)
    path = cache_path_for(location, cache)
    data = read_json_gz(path)
    if data is not None:
        try:
            return Lexicon.from_dict(data), LexiconInfo(location, path, built=False)
        except (KeyError, TypeError, ValueError) as exc:
            log.warning("lexicon cache %s malformed (%s); rebuilding", path, exc)
    log.info("building the FrameNet lexicon cache from %s (first use only)", location.path)
    lexicon = build_lexicon(location)
    write_json_gz(path, lexicon.to_dict())
    remove_siblings(path, "lexicon-*.json.gz")
    return lexicon, LexiconInfo(location, path, built=True)


