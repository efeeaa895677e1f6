"""The Python facade: explicit objects in, typed results out (the CLI is a thin shell on it)."""

from __future__ import annotations

import os
import time
from dataclasses import dataclass
from pathlib import Path

from frameplan.errors import FrameplanError
from frameplan.knowledge.lexicon import Lexicon, LexiconInfo, load_lexicon
from frameplan.knowledge.resources import WORDNET, locate
from frameplan.knowledge.store import KnowledgeStore
from frameplan.knowledge.wordnet import WordNetStats, wordnet_stats
from frameplan.nlp.pipeline import ModelInfo, load_spacy, model_info
from frameplan.paths import default_store_path

PathLike = str | os.PathLike[str]


@dataclass(frozen=True)
class FrameNetReport:
    info: LexiconInfo
    version: str
    frames: int
    lexical_units: int
    verb_units: int
    relations: int
    seconds: float


@dataclass(frozen=True)
class WordNetReport:
    path: Path
    origin: str
    stats: WordNetStats
    seconds: float


@dataclass(frozen=True)
class DataReport:
    """What ``frameplan data check`` found; a section is None when its resource is missing."""

    framenet: FrameNetReport | None
    wordnet: WordNetReport | None
    spacy: ModelInfo | None
    problems: tuple[FrameplanError, ...]

    @property
    def ok(self) -> bool:
        return not self.problems


def framenet_report(data_dir: PathLike | None = None) -> tuple[Lexicon, FrameNetReport]:
    started = time.perf_counter()
    lexicon, info = load_lexicon(data_dir)
    return lexicon, FrameNetReport(
        info=info, version=lexicon.version, frames=len(lexicon.frames),
        lexical_units=len(lexicon.lexical_units), verb_units=lexicon.count_pos("v"),
        relations=len(lexicon.relations), seconds=time.perf_counter() - started)


def check_data(data_dir: PathLike | None = None, *, spacy: bool = True) -> DataReport:
    """Locate and summarise every resource; collect problems instead of stopping at the first."""
    problems: list[FrameplanError] = []
    fn_report = wn_report = model = None
    try:
        _, fn_report = framenet_report(data_dir)
    except FrameplanError as exc:
        problems.append(exc)
    try:
        started = time.perf_counter()
        location = locate(WORDNET, data_dir)
        wn_report = WordNetReport(location.path, location.origin, wordnet_stats(location),
                                  time.perf_counter() - started)
    except FrameplanError as exc:
        problems.append(exc)
    if spacy:
        try:
            model = model_info(load_spacy())
        except FrameplanError as exc:
            problems.append(exc)
    return DataReport(fn_report, wn_report, model, tuple(problems))


def open_store(path: PathLike | None = None) -> KnowledgeStore:
    """The knowledge store at ``path`` (default: FRAMEPLAN_DB or the user data directory)."""
    return KnowledgeStore(path if path is not None else default_store_path())
