"""Learn role rules from the in-domain train split: (frame, relation) → frame element.

For every gold element whose head word is a dependent of its target, count the relation
under which it hangs. The counts become src/frameplan/nlp/data/role_rules.learned.tsv; the
hand-written role_rules.tsv beside it still comes first. Only the train split is read.
Run:  .venv/bin/python tools/role_rules.py [--report]
"""

from __future__ import annotations

import argparse
from collections import Counter
from pathlib import Path

from frameplan.eval.roles import gold_head
from frameplan.knowledge.annotations import read_gold
from frameplan.nlp.dependencies import dependents, subject_of_state
from frameplan.nlp.pipeline import load_spacy
from frameplan.nlp.role_rules import LEARNED_FILE, data_path

ROOT = Path(__file__).resolve().parents[1]
TRAIN = ROOT / "src" / "frameplan" / "corpora" / "indomain" / "train.jsonl"
MIN_GENERIC = 3  # a '*' rule needs this many examples over all frames


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--report", action="store_true", help="print elements no relation reaches")
    args = ap.parse_args()
    nlp = load_spacy()
    counts: Counter = Counter()
    generic: Counter = Counter()
    unreached: Counter = Counter()
    for s in read_gold(TRAIN):
        doc = nlp(s.text)
        for ann in s.frames:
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
    lines = ["# Learned by tools/role_rules.py from the in-domain train split; do not edit.",
             "# frame<TAB>relation<TAB>element<TAB>count"]
    for (frame, rel, el), n in sorted(counts.items(), key=lambda kv: (kv[0][0], kv[0][1],
                                                                       -kv[1])):
        lines.append(f"{frame}\t{rel}\t{el}\t{n}")
    for (rel, el), n in sorted(generic.items(), key=lambda kv: (kv[0][0], -kv[1])):
        if n >= MIN_GENERIC:
            lines.append(f"*\t{rel}\t{el}\t{n}")
    out = data_path(LEARNED_FILE)
    out.write_text("\n".join(lines) + "\n", encoding="utf-8")
    print(f"{len(lines) - 2} rules from {sum(counts.values())} elements -> {out}; "
          f"{sum(unreached.values())} elements no relation reaches")
    if args.report:
        for key, n in unreached.most_common(60):
            print(f"  {n:3d}  {key}")


if __name__ == "__main__":
    main()
