"""End-to-end planning latency per instruction (parse, knowledge, grounding, local plans,
simulator check), beside spaCy alone on the same texts in the same run.

Run: .venv/bin/python bench/plan.py [--repeat N] [--db PATH]
Instructions: frameplan's own examples on the shipped worlds (the two case studies, single
and multi-clause commands, desires, one grounding failure). Knowledge: a fresh store (or
--db) with the default knowledge, the shipped KB and, when present, the open knowledge
directory. The planner is warmed up on two other instructions first. "first call" is each
instruction's first plan in the process (its parse and local plans not yet cached); "warm"
is the same instruction planned again (parses and local plans are remembered).
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

from frameplan import api
from frameplan.knowledge.store import KnowledgeStore

INSTRUCTIONS = [
    ("clean up toys", "toys"),
    ("I have a headache", "headache"),
    ("go to the kitchen, take the coke and bring it to me", "home"),
    ("go to the kitchen", "home"),
    ("open the fridge", "home"),
    ("find the toys", "toys"),
    ("pick up the ball", "toys"),
    ("bring me a drink", "kitchen"),
    ("take the beer out of the fridge", "kitchen"),
    ("put the cup on the table", "kitchen"),
    ("bring Lucas a coke", "home"),
    ("go to the sitting person in the kids room", "home"),
    ("bring the coke to the person in the red jacket", "home"),
    ("give the coke to Emma", "home"),
    ("I am thirsty", "kitchen"),
    ("serve a drink", "kitchen"),
    ("put the doll in the toybox", "toys"),
    ("take the apple from the fruit bowl", "home"),
    ("close the cupboard", "home"),
    ("take the apple on the shelf", "home"),  # a grounding failure, timed too
]
WARM_UP = [("bring me the milk", "home"), ("pick up the teddy", "toys")]


def pct(values, q):
    values = sorted(values)
    return values[min(len(values) - 1, int(q * len(values)))]


def line(name: str, values: list[float]) -> str:
    return (f"{name:<22} p50 {statistics.median(values):7.2f} ms   p95 {pct(values, 0.95):7.2f}"
            f" ms   (n={len(values)})")


def main() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("--repeat", type=int, default=5)
    p.add_argument("--db", help="knowledge store (default: a fresh one with the shipped KB)")
    args = p.parse_args()
    started = time.perf_counter()
    db = Path(args.db) if args.db else Path(tempfile.mkdtemp()) / "kb.sqlite"
    with KnowledgeStore(db) as store:
        planner = api.load_planner(store=store)
        worlds = {name: api.resolve_world(name) for _, name in INSTRUCTIONS + WARM_UP}
        load = time.perf_counter() - started
        for text, name in WARM_UP:
            planner.plan(text, worlds[name])
        spacy_ms, first_ms, warm_ms = [], [], []
        planned = 0
        for text, name in INSTRUCTIONS:
            t0 = time.perf_counter()
            plan = planner.plan(text, worlds[name])
            first_ms.append(1000 * (time.perf_counter() - t0))
            planned += plan.ok
            for _ in range(args.repeat):
                t0 = time.perf_counter()
                planner.plan(text, worlds[name])
                warm_ms.append(1000 * (time.perf_counter() - t0))
                t0 = time.perf_counter()
                planner.parser.nlp(text)
                spacy_ms.append(1000 * (time.perf_counter() - t0))
        stats = store.stats()
    print(f"{len(INSTRUCTIONS)} instructions ({planned} planned) x {args.repeat} repeats; "
          f"planner loaded in {load:.2f} s; store: {stats.tasks} tasks, {stats.help} help "
          f"entries")
    print(line("spaCy alone", spacy_ms))
    print(line("plan, first call", first_ms))
    print(line("plan, warm", warm_ms))


if __name__ == "__main__":
    main()
