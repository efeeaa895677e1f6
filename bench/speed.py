"""The speed targets of the service in one run: cold start, spaCy alone, parse and plan per
instruction, warm repeats, batch throughput and the local planner, each beside its target.

Run: .venv/bin/python bench/speed.py [--instructions bench/data/instructions.jsonl]
         [--repeat 3] [--cold 5] [--knowledge open|shipped] [--batches 3]

Instructions: bench/data/instructions.jsonl, frameplan's own single-clause household
commands (and a few tasks and desires of the shipped KB) over the four shipped worlds, each
text distinct. Knowledge: a fresh store with the shipped KB and, by default, the open
knowledge directory's files (as ``frameplan serve`` has them).

- cold start: a new ``frameplan plan TEXT --json`` process, from its start until its plan
  is printed (median of --cold runs after one run that may build caches);
- spaCy alone: ``nlp(text)`` per instruction, in the same process as the rest;
- parse: the semantic parser on each text (frames, roles, recovery);
- plan, first call: each instruction planned once, in file order, by a planner warmed up on
  two other instructions: its parse and its local plans are new, what earlier instructions
  left in the planner's caches (a local plan of the same problem) is used, as in a service;
- plan, first call, indexed store: a new planner on the same store, as after a restart:
  the store's parse index holds the task titles, steps and desires the first calls parsed
  (what ``frameplan kb index`` leaves for all of them); instructions and local plans are new
  to it;
- plan, warm repeat: the same instructions planned again, --repeat times;
- local planner: the time of each local plan (clingo, replay in the simulator) that the
  first calls made, those answered from a problem solved before that is the same up to
  the names of its entities included (``planning.renaming``; their number is printed);
- batch parse: the semantic parser on all texts in spaCy batches (``frameplan parse
  IN.jsonl``);
- batch: a fresh planner (on the indexed store) plans all instructions as ``frameplan plan
  IN.jsonl`` does (texts parsed in spaCy batches first), in one process and in one per
  core (``--jobs``); the one-process plans must have the status and the length of the
  one-by-one plans (clingo may pick another plan of the same length: "moveto the cup" or
  "moveto the table it stands on"). Then, as in a service that has run a while: a fresh
  planner plans every other instruction one by one, and the rest as a batch, in one
  process and in one per core. Each batch line is the median of --batches runs, each on
  a fresh planner, with the lowest and highest beside it.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from frameplan import api
from frameplan.knowledge.store import KnowledgeStore

HERE = Path(__file__).resolve().parent
WARM_UP = [("bring me a glass of milk", "home"), ("pick up the teddy bear", "toys")]
COLD_TEXT = "bring me the coke"


def pct(values: list[float], q: float) -> float:
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, int(q * len(ordered)))]


def ms(values: list[float]) -> tuple[float, float]:
    return statistics.median(values) * 1000, pct(values, 0.95) * 1000


def cold_start(runs: int) -> tuple[float, list[float]]:
    """Seconds from a new process's start to its printed plan: the first run, the others."""
    exe = Path(sys.executable).with_name("frameplan")
    times = []
    for _ in range(runs + 1):
        started = time.perf_counter()
        proc = subprocess.Popen([str(exe), "plan", COLD_TEXT, "--json"],
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        line = proc.stdout.readline()
        times.append(time.perf_counter() - started)
        proc.communicate()
        if not line.startswith("{"):
            raise SystemExit(f"frameplan plan printed no plan: {line!r}")
    return times[0], times[1:]


def machine() -> str:
    load = os.getloadavg()
    info = Path("/proc/cpuinfo")
    lines = info.read_text("utf-8").splitlines() if info.exists() else []
    cpu = next((ln.split(":", 1)[1].strip() for ln in lines if ln.startswith("model name")),
               platform.processor())
    return (f"{os.cpu_count()} cores ({cpu}), Python {platform.python_version()}, load "
            f"average {load[0]:.2f} / {load[1]:.2f} / {load[2]:.2f} (1 / 5 / 15 min)")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--instructions", default=str(HERE / "data" / "instructions.jsonl"))
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--cold", type=int, default=5, help="cold-start runs (0: skip)")
    ap.add_argument("--knowledge", choices=("open", "shipped"), default="open")
    ap.add_argument("--batches", type=int, default=3,
                    help="runs of each fresh-planner batch (the median is reported)")
    args = ap.parse_args()
    rows = [json.loads(line) for line in Path(args.instructions).read_text("utf-8").splitlines()
            if line.strip()]
    requests = [api.parse_plan_request(r) for r in rows]
    print(f"machine: {machine()}")

    started = time.perf_counter()
    db = Path(tempfile.mkdtemp()) / "kb.sqlite"
    store = KnowledgeStore(db)
    open_knowledge = args.knowledge == "open"
    planner = api.load_planner(store=store, open_knowledge=open_knowledge)
    parser = planner.parser
    worlds = {name: api.resolve_world(name) for name in
              {r.world for r in requests} | {w for _, w in WARM_UP}}
    loaded = time.perf_counter() - started
    stats = store.stats()
    print(f"{len(requests)} instructions; planner loaded in {loaded:.1f} s; store: "
          f"{stats.tasks} tasks, {stats.help} help entries")
    for text, name in WARM_UP:
        planner.plan(text, worlds[name])

    spacy_s, parse_s = [], []
    for r in requests:
        t0 = time.perf_counter()
        parser.nlp(r.text)
        t1 = time.perf_counter()
        parser.parse(r.text)
        t2 = time.perf_counter()
        spacy_s.append(t1 - t0)
        parse_s.append(t2 - t1)
    first_s, plans = [], []
    for r in requests:
        t0 = time.perf_counter()
        plan = planner.plan(r.text, worlds[r.world])
        first_s.append(time.perf_counter() - t0)
        plans.append(plan.as_dict(r.id))
    warm_s = []
    for _ in range(args.repeat):
        for r in requests:
            t0 = time.perf_counter()
            planner.plan(r.text, worlds[r.world])
            warm_s.append(time.perf_counter() - t0)
    local_s = [p.seconds for s in planner._steppers.values() for p in s._plans.values()]

    def fresh_planner():
        fresh = api.load_planner(store=store, parser=parser, open_knowledge=open_knowledge)
        fresh_worlds = {name: api.resolve_world(name, parser.taxonomy) for name in worlds}
        for text, name in WARM_UP:
            fresh.plan(text, fresh_worlds[name])
        return fresh, fresh_worlds

    # a restart: a new planner on the same store, whose parse index now holds the task
    # titles, steps and desires the first calls parsed (as `frameplan kb index` leaves it)
    restarted, restarted_worlds = fresh_planner()
    restart_s = []
    for r in requests:
        t0 = time.perf_counter()
        restarted.plan(r.text, restarted_worlds[r.world])
        restart_s.append(time.perf_counter() - t0)

    def fresh_batch(jobs: int, half_warm: bool = False) -> tuple[float, list[dict]]:
        """Seconds of one batch on a fresh planner (having planned the other half first,
        with ``half_warm``), and its plans."""
        fresh, fresh_worlds = fresh_planner()
        todo = requests
        if half_warm:
            for r in requests[1::2]:
                fresh.plan(r.text, fresh_worlds[r.world])
            todo = requests[::2]
        t0 = time.perf_counter()
        out = api.plan_instructions(fresh, todo, fresh_worlds, jobs=jobs)
        return time.perf_counter() - t0, out

    def median_rate(jobs: int, half_warm: bool = False, done: tuple[float, ...] = ()
                    ) -> tuple[float, float, float]:
        """Instructions per second: the median, lowest and highest of --batches runs (the
        machine's speed varies from one second to the next); ``done``: seconds of runs
        made already."""
        n = len(requests[::2]) if half_warm else len(requests)
        seconds = [*done, *(fresh_batch(jobs, half_warm)[0]
                            for _ in range(max(1, args.batches) - len(done)))]
        rates = [n / x for x in seconds]
        return statistics.median(rates), min(rates), max(rates)

    batch_s, batch = fresh_batch(1)
    same = sum(1 for a, b in zip(plans, batch, strict=True)
               if (a["status"], len(a["actions"])) == (b["status"], len(b["actions"])))
    identical = sum(1 for a, b in zip(plans, batch, strict=True)
                    if (a["status"], a["actions"]) == (b["status"], b["actions"]))
    jobs = os.cpu_count() or 1
    one_rate = median_rate(1, done=(batch_s,))
    fresh_forked_rate = median_rate(jobs)
    warm_rate = median_rate(1, half_warm=True)
    forked_rate = median_rate(jobs, half_warm=True)
    texts = [r.text for r in requests]
    t0 = time.perf_counter()
    parser.parse_many(texts)
    parse_rate = len(texts) / (time.perf_counter() - t0)
    planned = sum(1 for p in plans if p["status"] == "planned")

    cold = cold_start(args.cold) if args.cold else None
    sp50, sp95 = ms(spacy_s)
    pa50, pa95 = ms(parse_s)
    f50, f95 = ms(first_s)
    w50, w95 = ms(warm_s)
    r50, r95 = ms(restart_s)
    l50, l95 = ms(local_s) if local_s else (0.0, 0.0)
    ratio = statistics.mean(first_s) / statistics.mean(spacy_s)

    def verdict(ok: bool) -> str:
        return "met" if ok else "MISSED"

    print(f"{planned} of {len(requests)} planned; batch plans of the one-by-one status and "
          f"length: {same} of {len(requests)} ({identical} identical)")
    print(f"{'':34} {'p50 ms':>8} {'p95 ms':>8}   target")
    print(f"{'spaCy alone':34} {sp50:8.2f} {sp95:8.2f}")
    print(f"{'parse (spaCy + frames + roles)':34} {pa50:8.2f} {pa95:8.2f}   "
          f"({pa50 / sp50:.1f}x spaCy at p50)")
    print(f"{'plan, first call (end to end)':34} {f50:8.2f} {f95:8.2f}   p50 <= 15, p95 <= 60: "
          f"{verdict(f50 <= 15)} / {verdict(f95 <= 60)}")
    print(f"{'plan / spaCy, per sentence':34} {f50 / sp50:7.1f}x {f95 / sp95:7.1f}x   "
          f"<= 8x: {verdict(f50 / sp50 <= 8)} at p50, {verdict(ratio <= 8)} in the mean "
          f"({ratio:.1f}x)")
    print(f"{'plan, first call, indexed store':34} {r50:8.2f} {r95:8.2f}   p50 <= 15, "
          f"p95 <= 60: {verdict(r50 <= 15)} / {verdict(r95 <= 60)}   (a new planner; "
          f"mean {statistics.mean(restart_s) / statistics.mean(spacy_s):.1f}x spaCy)")
    print(f"{'plan, warm repeat':34} {w50:8.2f} {w95:8.2f}   (n={len(warm_s)})")
    kept = planner._solved
    print(f"{'local planner (each local plan)':34} {l50:8.2f} {l95:8.2f}   (n={len(local_s)}; "
          f"clingo ran on {kept.solved}, {kept.one_action} were one action found without "
          f"it, {kept.answered} answered from a problem the same up to names)")
    def rated(r: tuple[float, float, float]) -> str:
        return (f"{r[0]:.0f} instructions/s (median of {max(1, args.batches)}; "
                f"{r[1]:.0f}-{r[2]:.0f})   >= 300/s: {verdict(r[0] >= 300)}")

    print(f"batch, fresh planner (indexed store): {len(requests)} instructions at "
          f"{rated(one_rate)}")
    print(f"batch, the same in {jobs} processes (--jobs {jobs}): {rated(fresh_forked_rate)}")
    print(f"batch, planner that planned the other half first: {len(requests[::2])} "
          f"instructions at {rated(warm_rate)}")
    print(f"batch, the same in {jobs} processes (--jobs {jobs}): {rated(forked_rate)}")
    print(f"batch parse (frameplan parse IN.jsonl: spaCy batches, frames, roles): "
          f"{parse_rate:.0f} instructions/s   >= 300/s: {verdict(parse_rate >= 300)}")
    if cold is not None:
        first, runs = cold
        print(f"cold start (new process to first plan): median {statistics.median(runs):.2f} s, "
              f"max {max(runs):.2f} s over {len(runs)} runs (first run {first:.2f} s)   "
              f"<= 3 s: {verdict(statistics.median(runs) <= 3)}")
    print(f"machine at the end: {machine()}")
    store.close()


if __name__ == "__main__":
    main()
