"""Wall-clock time of the Test 1 and Test 2 runs (`frameplan eval tasks|desires`).

Run: .venv/bin/python bench/experiments.py [--tasks-only] [--wording as-written|articles]
Prints the seconds of each set and round, and of the whole run including loading the
parser, Re-FrameNet and the worlds, and building the evaluation store. The goal for Test 1
on the VirtualHome tasks (four rounds, dev and test) is at most 5 minutes.
"""

from __future__ import annotations

import argparse
import time

from frameplan import api


def show(name: str, results: dict, started: float) -> None:
    for key, seconds in results["seconds"].items():
        if key != "total":
            print(f"{name:8} {key:24} {seconds:7.1f} s")
    print(f"{name:8} {'whole run':24} {time.perf_counter() - started:7.1f} s")


def main() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("--tasks-only", action="store_true")
    p.add_argument("--wording", default="articles", choices=("as-written", "articles"))
    p.add_argument("--set", action="append", dest="sets",
                   help="task sets (default: virtualhome and conceptnet)")
    args = p.parse_args()
    started = time.perf_counter()
    show("Test 1", api.evaluate_tasks(sets=args.sets, wording=args.wording), started)
    if not args.tasks_only:
        started = time.perf_counter()
        show("Test 2", api.evaluate_desires(), started)


if __name__ == "__main__":
    main()
