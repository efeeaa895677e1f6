"""Full parse latency (spaCy + frames + roles + recovery) per instruction, beside spaCy alone.

Run: .venv/bin/python bench/parse.py [--repeat N]
Instructions: the in-domain dev sentences and the dev flows' multi-clause commands, each
parsed warm, N times; spaCy alone is timed in the same run on the same texts.
"""

from __future__ import annotations

import argparse
import statistics
import time

from frameplan import api
from frameplan.eval.flows import read_flows
from frameplan.knowledge.annotations import read_gold


def pct(values, q):
    values = sorted(values)
    return values[min(len(values) - 1, int(q * len(values)))]


def main() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("--repeat", type=int, default=3)
    args = p.parse_args()
    started = time.perf_counter()
    parser = api.load_semantic_parser()
    parser.parse("warm up: put the cup on the table")
    load = time.perf_counter() - started
    texts = [s.text for s in read_gold(api.in_domain_path("dev"))]
    texts += [r["text"] for r in read_flows(split="dev") if "text" in r]
    spacy_ms, full_ms = [], []
    for _ in range(args.repeat):
        for text in texts:
            t0 = time.perf_counter()
            parser.nlp(text)
            t1 = time.perf_counter()
            parser.parse(text)
            t2 = time.perf_counter()
            spacy_ms.append(1000 * (t1 - t0))
            full_ms.append(1000 * (t2 - t1))
    print(f"{len(texts)} instructions x {args.repeat}; models loaded in {load:.2f} s")
    print(f"spaCy alone   p50 {statistics.median(spacy_ms):6.2f} ms   p95 "
          f"{pct(spacy_ms, 0.95):6.2f} ms")
    print(f"full parse    p50 {statistics.median(full_ms):6.2f} ms   p95 "
          f"{pct(full_ms, 0.95):6.2f} ms   (spaCy + frames + roles + recovery)")


if __name__ == "__main__":
    main()
