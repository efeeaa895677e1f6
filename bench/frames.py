"""Frame identification latency: spaCy's own parse vs what frameplan adds per target.

Run: .venv/bin/python bench/frames.py [--model PATH] [--repeat N]
Sentences: the in-domain dev set. Prints medians and 95th percentiles (no verdicts).
"""

from __future__ import annotations

import argparse
import statistics
import time

from frameplan import api
from frameplan.knowledge.annotations import read_gold
from frameplan.nlp.pipeline import load_spacy


def pct(values, q):
    values = sorted(values)
    return values[min(len(values) - 1, int(q * len(values)))]


def main() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("--model")
    p.add_argument("--repeat", type=int, default=5)
    args = p.parse_args()
    started = time.perf_counter()
    identifier = api.load_frame_identifier(args.model)
    nlp = load_spacy()
    print(f"load (lexicon cache + model + spaCy): {time.perf_counter() - started:.2f} s")
    texts = [s.text for s in read_gold(api.in_domain_path("dev"))]
    for text in texts[:20]:  # warm-up
        identifier.predict(nlp(text))
    parse_ms, target_ms, per_target_ms = [], [], []
    n_targets = 0
    for _ in range(args.repeat):
        for text in texts:
            t0 = time.perf_counter()
            doc = nlp(text)
            t1 = time.perf_counter()
            preds = identifier.predict(doc)
            t2 = time.perf_counter()
            parse_ms.append(1000 * (t1 - t0))
            target_ms.append(1000 * (t2 - t1))
            if preds:
                per_target_ms.append(1000 * (t2 - t1) / len(preds))
            n_targets += len(preds)
    print(f"{len(texts)} sentences x {args.repeat}, {n_targets / args.repeat:.0f} targets a pass")
    print(f"spaCy parse per sentence:        median {statistics.median(parse_ms):.3f} ms, "
          f"p95 {pct(parse_ms, .95):.3f} ms")
    print(f"frameplan targets+frames/sentence: median {statistics.median(target_ms):.3f} ms, "
          f"p95 {pct(target_ms, .95):.3f} ms")
    print(f"frameplan per target:            median {statistics.median(per_target_ms):.3f} ms, "
          f"p95 {pct(per_target_ms, .95):.3f} ms")


if __name__ == "__main__":
    main()
