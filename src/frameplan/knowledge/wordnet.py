"""WordNet 3.0 access: the reader, class membership through hypernyms, and summary counts."""

from __future__ import annotations

import hashlib
import json
import os
from dataclasses import dataclass
from pathlib import Path

from frameplan.knowledge.resources import WORDNET, Location, locate, open_wordnet
from frameplan.paths import cache_dir


@dataclass(frozen=True)
class WordNetStats:
    version: str
    synsets: dict[str, int]  # by POS letter: n, v, a, s, r

    @property
    def total(self) -> int:
        return sum(self.synsets.values())


def load_wordnet(data_dir: str | os.PathLike[str] | None = None):
    """NLTK's WordNet reader over the located copy, with the location it came from."""
    location = locate(WORDNET, data_dir)
    return open_wordnet(location), location


def is_a(wn, word: str, ancestor: str, pos: str = "n") -> bool:
    """True when some sense of ``word`` has some sense of ``ancestor`` among its hypernyms."""
    targets = set(wn.synsets(ancestor, pos=pos))
    if not targets:
        return False
    for synset in wn.synsets(word, pos=pos):
        closure = set(synset.closure(lambda s: s.hypernyms() + s.instance_hypernyms()))
        if synset in targets or closure & targets:
            return True
    return False


def wordnet_stats(location: Location, *, cache: Path | None = None) -> WordNetStats:
    """Version and synset counts; counting reads all of WordNet, so the result is cached."""
    key = hashlib.sha256(f"wn|{location.fingerprint()}".encode()).hexdigest()[:20]
    path = (cache or cache_dir()) / f"wordnet-stats-{key}.json"
    if path.is_file():
        try:
            data = json.loads(path.read_text(encoding="utf-8"))
            return WordNetStats(data["version"], dict(data["synsets"]))
        except (OSError, ValueError, KeyError):
            pass  # rebuilt below
    wn = open_wordnet(location)
    counts: dict[str, int] = {}
    for synset in wn.all_synsets():
        counts[synset.pos()] = counts.get(synset.pos(), 0) + 1
    stats = WordNetStats(str(wn.get_version()), counts)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(".tmp")
    tmp.write_text(json.dumps({"version": stats.version, "synsets": counts}), encoding="utf-8")
    os.replace(tmp, path)
    return stats
