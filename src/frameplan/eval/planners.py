"""The global planners an evaluation runs: one knowledge store, one parse per text, the
robot's own primitives table, and one planner per round of the paper's Table 6.

A store is built for the run (never the user's): the shipped KB plus the open knowledge
files of a directory, imported as ``frameplan kb import-dir`` does. The rounds share one
semantic parser whose parses are kept, so every text is parsed once however many rounds
read it (a round without recovery drops the recovered roles itself).
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path

from frameplan.knowledge.action_model import ActionModel
from frameplan.knowledge.frame_equivalences import load_frame_equivalences
from frameplan.knowledge.hypernyms import Hypernyms
from frameplan.knowledge.importers import KNOWN_FILES, import_file
from frameplan.knowledge.kb import ensure_shipped
from frameplan.knowledge.primitives import robot_primitives
from frameplan.knowledge.reframenet import ReFrameNet
from frameplan.knowledge.role_defaults import load_role_defaults
from frameplan.knowledge.store import KnowledgeStore
from frameplan.nlp.smr import SemanticParser
from frameplan.planning.global_plan import PlannerConfig
from frameplan.planning.global_planner import GlobalPlanner
from frameplan.planning.world import World
from frameplan.types import ParsedInstruction


class CachingParser:
    """A SemanticParser that parses each text (or flow of texts) once."""

    def __init__(self, parser: SemanticParser) -> None:
        self._parser = parser
        self._flows: dict[tuple[str, ...], ParsedInstruction] = {}
        self.lexicon = parser.lexicon
        self.taxonomy = parser.taxonomy

    def parse(self, text: str) -> ParsedInstruction:
        key = (text,)
        if key not in self._flows:
            self._flows[key] = self._parser.parse(text)
        return self._flows[key]

    def parse_flow(self, items: Sequence[str], *, flow: bool = True) -> ParsedInstruction:
        key = ("\x00flow" if flow else "\x00one", *items)
        if key not in self._flows:
            self._flows[key] = self._parser.parse_flow(list(items), flow=flow)
        return self._flows[key]

    def __getattr__(self, name: str):
        return getattr(self._parser, name)


def evaluation_store(path: str | os.PathLike[str], knowledge: str | os.PathLike[str] | None,
                     files: Sequence[str] = tuple(KNOWN_FILES)) -> KnowledgeStore:
    """A fresh store at ``path``: the shipped KB and the given open-knowledge files of the
    directory ``knowledge`` (those it has)."""
    store = KnowledgeStore(path)
    ensure_shipped(store)
    if knowledge is not None:
        for name in files:
            source = Path(knowledge) / name
            if source.is_file():
                import_file(store, source, KNOWN_FILES[name])
    return store


class RoundPlanners:
    """One global planner per round for a robot, sharing parser, store and knowledge."""

    def __init__(self, parser: CachingParser, store: KnowledgeStore, library: ReFrameNet,
                 robot: ActionModel, world: World, hypernyms: Hypernyms,
                 **overrides) -> None:
        lexicon = parser.lexicon
        self._common = dict(
            lexicon=lexicon, taxonomy=parser.taxonomy, hypernyms=hypernyms,
            primitives=robot_primitives(robot, lexicon),
            defaults=load_role_defaults(lexicon=lexicon),
            equivalences=load_frame_equivalences(lexicon=lexicon))
        self._args = (parser, store, library, robot, world)
        self._overrides = overrides  # PlannerConfig fields, the same for every round
        self._planners: dict[str, GlobalPlanner] = {}

    def __getitem__(self, round_name: str) -> GlobalPlanner:
        if round_name not in self._planners:
            self._planners[round_name] = GlobalPlanner(
                *self._args, config=PlannerConfig.round(round_name, **self._overrides),
                **self._common)
        return self._planners[round_name]
