"""Learn role rules from annotated text: (frame, relation) → frame element.

For every gold element whose head word is a dependent of its target, count the relation
under which it hangs. From the in-domain train split the counts become
src/frameplan/nlp/data/role_rules.learned.tsv; with --framenet, from FrameNet 1.7's verb
exemplars and the full-text documents outside the dev and test splits, they become
role_rules.framenet.tsv (frame rules only, tried after the in-domain ones). The
hand-written role_rules.tsv beside them still comes first. No held-out text is read.
Run:  .venv/bin/python tools/role_rules.py [--report] [--framenet]
"""

from __future__ import annotations

import argparse
import json
from collections import Counter
from pathlib import Path

from frameplan.eval.roles import gold_head
from frameplan.knowledge.annotations import read_gold
from frameplan.nlp.dependencies import dependents, subject_of_state
from frameplan.nlp.pipeline import load_spacy
from frameplan.nlp.role_rules import FRAMENET_FILE, LEARNED_FILE, data_path

ROOT = Path(__file__).resolve().parents[1]
TRAIN = ROOT / "src" / "frameplan" / "corpora" / "indomain" / "train.jsonl"
MIN_GENERIC = 3  # a '*' rule needs this many examples over all frames
MIN_FRAMENET = 3  # a FrameNet-learned rule needs this many examples in its frame
MIN_FRAMENET_SHARE = 0.2  # ... and this share of its (frame, relation) examples


def count(nlp, sentences, counts: Counter, generic: Counter, unreached: Counter, *,
          pos: str | None = None, n_process: int = 1) -> None:
    """Add the (frame, relation, element) counts of annotated sentences."""
    sentences = [s for s in sentences
                 if pos is None or any((f.lu or "").endswith("." + pos) for f in s.frames)]
    docs = nlp.pipe((s.text for s in sentences), batch_size=256, n_process=n_process)
    for s, doc in zip(sentences, docs, strict=True):
        for ann in s.frames:
            if pos is not None and not (ann.lu or "").endswith("." + pos):
                continue
            tokens = [t for t in doc if t.idx >= ann.target[0] and t.idx < ann.target[1]]
            if not tokens:
                continue
            head = next((t for t in tokens if t.head.i not in {x.i for x in tokens}), tokens[0])
            particles = frozenset((ann.lu or "").rpartition(".")[0].split()[1:])
            deps = dependents(doc, head.i, particles)
            if (ann.lu or "").endswith((".a", ".n")):
                deps = subject_of_state(doc, head.i) + deps
            by_head = {}
            for d in deps:
                by_head.setdefault(d.head_span(doc), d)
            for el in ann.elements:
                dep = by_head.get(gold_head(doc, el.span))
                if dep is None:
                    unreached[f"{ann.frame}.{el.name}: {s.text[el.span[0]:el.span[1]]}"] += 1
                    continue
                counts[(ann.frame, dep.relation, el.name)] += 1
                generic[(dep.relation, el.name)] += 1


def framenet_sentences():
    """FrameNet verb exemplars and full text, without the dev and test documents."""
    from frameplan.knowledge.framenet_corpus import FrameNetFiles, exemplars, fulltext
    from frameplan.knowledge.resources import FRAMENET, framenet_splits, locate

    splits = json.loads((framenet_splits(None) / "splits.json").read_text("utf-8"))
    held_out = list(splits.get("dev", [])) + list(splits.get("test", []))
    files = FrameNetFiles(locate(FRAMENET, None))
    try:
        yield from fulltext(files, exclude=held_out)
        yield from exemplars(files, pos=["v"])
    finally:
        files.close()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--report", action="store_true", help="print elements no relation reaches")
    ap.add_argument("--framenet", action="store_true",
                    help="learn from FrameNet 1.7 (verb exemplars and train full text)")
    args = ap.parse_args()
    nlp = load_spacy()
    counts: Counter = Counter()
    generic: Counter = Counter()
    unreached: Counter = Counter()
    if args.framenet:
        count(nlp, framenet_sentences(), counts, generic, unreached, pos="v", n_process=2)
        source, name = "FrameNet 1.7 (verb exemplars, train full text)", FRAMENET_FILE
    else:
        count(nlp, read_gold(TRAIN), counts, generic, unreached)
        source, name = "the in-domain train split", LEARNED_FILE
    lines = [f"# Learned by tools/role_rules.py from {source}; do not edit.",
             "# frame<TAB>relation<TAB>element<TAB>count"]
    totals: Counter = Counter()
    for (frame, rel, _), n in counts.items():
        totals[(frame, rel)] += n
    for (frame, rel, el), n in sorted(counts.items(), key=lambda kv: (kv[0][0], kv[0][1],
                                                                       -kv[1])):
        if not args.framenet or (n >= MIN_FRAMENET
                                 and n >= MIN_FRAMENET_SHARE * totals[(frame, rel)]):
            lines.append(f"{frame}\t{rel}\t{el}\t{n}")
    if not args.framenet:
        for (rel, el), n in sorted(generic.items(), key=lambda kv: (kv[0][0], -kv[1])):
            if n >= MIN_GENERIC:
                lines.append(f"*\t{rel}\t{el}\t{n}")
    out = data_path(name)
    out.write_text("\n".join(lines) + "\n", encoding="utf-8")
    print(f"{len(lines) - 2} rules from {sum(counts.values())} elements -> {out}; "
          f"{sum(unreached.values())} elements no relation reaches")
    if args.report:
        for key, n in unreached.most_common(60):
            print(f"  {n:3d}  {key}")


if __name__ == "__main__":
    main()
