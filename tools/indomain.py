"""Build the in-domain gold corpus from its authoring files, and validate it.

Authoring files (src/frameplan/corpora/indomain/src/*.jsonl) name spans by their text, so
that nobody counts characters by hand::

    {"id": "fetch-0001", "split": "train", "type": "task", "category": "fetch",
     "text": "Take the cup to the kitchen.",
     "frames": [{"frame": "Bringing", "lu": "take.v", "target": "Take",
                 "elements": {"Theme": "the cup", "Goal": "to the kitchen"}}]}

A span is an exact substring of ``text``; when it occurs more than once, ``"the cup@2"``
means its second occurrence. Run:  .venv/bin/python tools/indomain.py [--check]
which writes train.jsonl and dev.jsonl beside src/ (or, with --check, only validates).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from frameplan.knowledge.annotations import (
    AnnotatedSentence,
    ElementSpan,
    FrameAnnotation,
    locate_text,
    validate,
    write_gold,
)
from frameplan.knowledge.lexicon import load_lexicon

ROOT = Path(__file__).resolve().parents[1] / "src" / "frameplan" / "corpora" / "indomain"
SPLITS = ("train", "dev")
TYPES = ("task", "desire")


def convert(obj: dict) -> tuple[str, AnnotatedSentence]:
    text = obj["text"]
    if obj.get("split") not in SPLITS:
        raise ValueError(f"split must be one of {SPLITS}")
    if obj.get("type") not in TYPES:
        raise ValueError(f"type must be one of {TYPES}")
    frames = []
    for f in obj.get("frames", []):
        elements = tuple(ElementSpan(name, locate_text(text, ref))
                         for name, ref in (f.get("elements") or {}).items())
        frames.append(FrameAnnotation(f["frame"], locate_text(text, f["target"]),
                                      tuple(sorted(elements, key=lambda e: e.span)), f.get("lu")))
    frames.sort(key=lambda f: f.target)
    return obj["split"], AnnotatedSentence(obj["id"], text, tuple(frames), obj["type"],
                                           obj.get("category"))


def main(argv=None) -> int:
    p = argparse.ArgumentParser()
    p.add_argument("--check", action="store_true", help="validate only, write nothing")
    args = p.parse_args(argv)
    lexicon, _ = load_lexicon()
    out = {s: [] for s in SPLITS}
    errors, ids, texts = [], set(), set()
    for path in sorted((ROOT / "src").glob("*.jsonl")):
        for number, line in enumerate(path.open(encoding="utf-8"), start=1):
            if not line.strip():
                continue
            where = f"{path.name}:{number}"
            try:
                split, sentence = convert(json.loads(line))
            except (ValueError, KeyError, TypeError) as exc:
                errors.append(f"{where}: {exc}")
                continue
            errors += [f"{where}: {p}" for p in validate(sentence, lexicon)]
            if sentence.id in ids:
                errors.append(f"{where}: duplicate id {sentence.id}")
            if sentence.text.lower() in texts:
                errors.append(f"{where}: duplicate text {sentence.text!r}")
            ids.add(sentence.id)
            texts.add(sentence.text.lower())
            out[split].append(sentence)
    for e in errors:
        print(e, file=sys.stderr)
    counts = {s: len(v) for s, v in out.items()}
    targets = {s: sum(len(x.frames) for x in v) for s, v in out.items()}
    print(f"sentences {counts}, targets {targets}, errors {len(errors)}")
    if errors:
        return 1
    if not args.check:
        for split, sentences in out.items():
            write_gold(ROOT / f"{split}.jsonl", sorted(sentences, key=lambda s: s.id))
    return 0


if __name__ == "__main__":
    sys.exit(main())
