"""WordNet hypernym closures of noun synsets, cached so that WordNet is rarely opened.

Grounding "a drink" to the milk, or matching "the object" with "the glass", asks whether
one sense is a hypernym of another. Opening WordNet takes seconds (up to twenty on a busy
machine, during which a service answers nothing), so closures already computed are kept in
``<cache>/hypernyms-<fingerprint>.json.gz``, and a noun synset not there is closed over
the hypernym graph of all noun synsets, ``<cache>/hypernym-graph-<fingerprint>.json.gz``
(built once, from WordNet, and loaded in a fraction of a second). Only a name that is no
noun synset of the graph opens WordNet. New closures are written back.
"""

from __future__ import annotations

import hashlib
import logging
import os
from collections.abc import Iterable
from pathlib import Path

from frameplan.knowledge.cache import read_json_gz, remove_siblings, write_json_gz
from frameplan.knowledge.resources import WORDNET, locate, open_wordnet
from frameplan.paths import cache_dir

log = logging.getLogger(__name__)

CACHE_FORMAT = 1
GRAPH_FORMAT = 1


class Hypernyms:
    """synset name → the names of it and all its hypernyms (instance hypernyms included)."""

    def __init__(self, data_dir: str | os.PathLike[str] | None = None, *,
                 cache: Path | None = None) -> None:
        self._location = locate(WORDNET, data_dir)
        key = hashlib.sha256(f"{CACHE_FORMAT}|{self._location.fingerprint()}".encode()
                             ).hexdigest()[:20]
        self._path = (cache or cache_dir()) / f"hypernyms-{key}.json.gz"
        graph_key = hashlib.sha256(f"{GRAPH_FORMAT}|{self._location.fingerprint()}".encode()
                                   ).hexdigest()[:20]
        self._graph_path = self._path.with_name(f"hypernym-graph-{graph_key}.json.gz")
        self._graph: dict[str, tuple[str, ...]] | None = None
        data = read_json_gz(self._path)
        self._closures: dict[str, frozenset[str]] = {}
        if isinstance(data, dict):
            self._closures = {k: frozenset(v) for k, v in data.items()
                              if isinstance(v, list)}
        self._wn = None

    def closure(self, synset: str) -> frozenset[str]:
        """The synset and its hypernyms; an unknown name gives just itself."""
        found = self._closures.get(synset)
        if found is None:
            self.prepare([synset])
            found = self._closures[synset]
        return found

    def is_a(self, synset: str | None, ancestor: str | None) -> bool:
        """Whether ``ancestor`` is ``synset`` or one of its hypernyms."""
        if synset is None or ancestor is None:
            return False
        return synset == ancestor or ancestor in self.closure(synset)

    def prepare(self, synsets: Iterable[str | None]) -> None:
        """Compute (and cache) the closures of ``synsets`` not yet known, all at once."""
        missing = sorted({s for s in synsets if s and s not in self._closures})
        if not missing:
            return
        graph = self._noun_graph()
        for name in [m for m in missing if m in graph]:
            self._closures[name] = _closure(name, graph)
        missing = [m for m in missing if m not in graph]
        if missing and self._wn is None:
            log.info("opening WordNet for %d hypernym closures", len(missing))
            self._wn = open_wordnet(self._location)
        for name in missing:
            try:
                synset = self._wn.synset(name)
            except Exception:  # NLTK raises WordNetError or ValueError for a bad name
                self._closures[name] = frozenset({name})
                continue
            self._closures[name] = frozenset(
                {name} | {s.name() for s in synset.closure(
                    lambda s: s.hypernyms() + s.instance_hypernyms())})
        write_json_gz(self._path, {k: sorted(v) for k, v in self._closures.items()})
        remove_siblings(self._path, "hypernyms-*.json.gz")

    def ensure_graph(self) -> None:
        """Build the hypernym graph now if no cache holds it (it takes seconds, tens on a
        slow machine): a planner does this while loading, so that its first request does
        not spend its time budget opening WordNet. A cached graph is read on first use."""
        if not self._graph_path.is_file():
            self._noun_graph()

    def _noun_graph(self) -> dict[str, tuple[str, ...]]:
        """Noun synset → its hypernyms and instance hypernyms, for every noun synset."""
        if self._graph is None:
            data = read_json_gz(self._graph_path)
            try:
                names = data["names"]
                self._graph = {n: tuple(names[i] for i in up)
                               for n, up in zip(names, data["parents"], strict=True)}
            except (TypeError, KeyError, IndexError, ValueError):
                log.info("building the WordNet noun hypernym graph (first use only)")
                if self._wn is None:
                    self._wn = open_wordnet(self._location)
                self._graph = {s.name(): tuple(h.name() for h in s.hypernyms()
                                               + s.instance_hypernyms())
                               for s in self._wn.all_synsets("n")}
                index = {n: i for i, n in enumerate(self._graph)}
                write_json_gz(self._graph_path, {
                    "names": list(self._graph),
                    "parents": [[index[h] for h in up] for up in self._graph.values()]})
                remove_siblings(self._graph_path, "hypernym-graph-*.json.gz")
        return self._graph


def _closure(name: str, graph: dict[str, tuple[str, ...]]) -> frozenset[str]:
    """``name`` and every synset its hypernym edges reach (what NLTK's closure gives)."""
    seen, todo = {name}, [name]
    while todo:
        for parent in graph.get(todo.pop(), ()):
            if parent not in seen:
                seen.add(parent)
                todo.append(parent)
    return frozenset(seen)
