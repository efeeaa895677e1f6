"""FrameNet's annotated sentences: lexicographic exemplars and full-text documents.

NLTK's reader builds rich objects for every exemplar and needs about 80 ms per lexical unit
(some 18 minutes for FrameNet); training needs only the text, the target, the frame, the LU
and the frame-element spans. This module streams exactly that from the same XML files with
ElementTree. ``tests/test_framenet_corpus.py`` checks it against NLTK's reader.
"""

from __future__ import annotations

import zipfile
from collections.abc import Iterable, Iterator
from contextlib import contextmanager
from pathlib import Path
from xml.etree import ElementTree as ET

from frameplan.knowledge.annotations import AnnotatedSentence, ElementSpan, FrameAnnotation
from frameplan.knowledge.resources import Location

_NS = "{http://framenet.icsi.berkeley.edu}"


class FrameNetFiles:
    """Read-only access to the files of a FrameNet copy, zipped or unpacked."""

    def __init__(self, location: Location) -> None:
        self.location = location
        self._zip = zipfile.ZipFile(location.path) if location.is_zip else None
        self._prefix = f"{location.corpus.package}/"

    def names(self, folder: str) -> list[str]:
        """File names (``lu/lu10.xml``) in ``folder``, sorted."""
        if self._zip is not None:
            start = self._prefix + folder + "/"
            return sorted(n[len(self._prefix):] for n in self._zip.namelist()
                          if n.startswith(start) and n.endswith(".xml"))
        base = self.location.path
        return sorted(str(p.relative_to(base)) for p in (base / folder).glob("*.xml"))

    @contextmanager
    def open(self, name: str):
        if self._zip is not None:
            with self._zip.open(self._prefix + name) as fh:
                yield fh
        else:
            with (Path(self.location.path) / name).open("rb") as fh:
                yield fh

    def close(self) -> None:
        if self._zip is not None:
            self._zip.close()


def _labels(aset: ET.Element, layer: str) -> list[ET.Element]:
    return [label for lay in aset.iter(_NS + "layer")
            if lay.get("name") == layer and lay.get("rank", "1") == "1"
            for label in lay.iter(_NS + "label")]


def _annotation(aset: ET.Element, frame: str, lu: str) -> FrameAnnotation | None:
    targets = sorted((int(t.get("start")), int(t.get("end")) + 1)
                     for t in _labels(aset, "Target") if t.get("start") is not None)
    if not targets:
        return None
    elements = tuple(sorted(
        (ElementSpan(fe.get("name"), (int(fe.get("start")), int(fe.get("end")) + 1))
         for fe in _labels(aset, "FE") if fe.get("start") is not None),
        key=lambda e: e.span))
    return FrameAnnotation(frame, targets[0], elements, lu)


def fulltext_corpora(files: FrameNetFiles) -> frozenset[str]:
    """IDs of the corpora that FrameNet's full-text documents come from."""
    with files.open("fulltextIndex.xml") as fh:
        root = ET.parse(fh).getroot()
    return frozenset(c.get("ID") for c in root.iter(_NS + "corpus"))


def _sentences(root: ET.Element, source: str, default: tuple[str, str] | None,
               skip_corpora: frozenset[str] = frozenset()):
    for sent in root.iter(_NS + "sentence"):
        if sent.get("corpID") in skip_corpora:
            continue
        text_el = sent.find(_NS + "text")
        if text_el is None or not text_el.text:
            continue
        frames = []
        for aset in sent.iter(_NS + "annotationSet"):
            frame, lu = aset.get("frameName"), aset.get("luName")
            if frame is None and default is not None:
                frame, lu = default
            if frame is None or lu is None:
                continue
            ann = _annotation(aset, frame, lu)
            if ann is not None:
                frames.append(ann)
        if frames:
            frames.sort(key=lambda f: f.target)
            yield AnnotatedSentence(f"{source}#{sent.get('ID')}", text_el.text, tuple(frames))


def exemplars(files: FrameNetFiles, *, pos: Iterable[str] | None = None
              ) -> Iterator[AnnotatedSentence]:
    """The lexicographic exemplar sentences of every LU (one frame annotation each).

    LU files also repeat the annotations of full-text sentences (about 27,000, including
    the dev and test documents and one test document missing from the index); every
    sentence from a full-text corpus is skipped here, so that held-out documents never leak
    into training and the training documents are read once, by ``fulltext``.
    """
    wanted = None if pos is None else {p.lower() for p in pos}
    skip = fulltext_corpora(files)
    for name in files.names("lu"):
        with files.open(name) as fh:
            root = ET.parse(fh).getroot()
        lu, frame = root.get("name"), root.get("frame")
        if wanted is not None and lu.rsplit(".", 1)[-1].lower() not in wanted:
            continue
        yield from _sentences(root, f"lu:{lu}", (frame, lu), skip)


def fulltext(files: FrameNetFiles, documents: Iterable[str] | None = None,
             *, exclude: Iterable[str] = ()) -> Iterator[AnnotatedSentence]:
    """Sentences of full-text documents (by name, without ``.xml``), all targets each."""
    skip = set(exclude)
    names = [f"fulltext/{d}.xml" for d in documents] if documents is not None else \
        files.names("fulltext")
    for name in names:
        doc = Path(name).stem
        if doc in skip:
            continue
        with files.open(name) as fh:
            root = ET.parse(fh).getroot()
        yield from _sentences(root, f"doc:{doc}", None)
