"""Foundation benchmarks: lexicon cache load, full-process `data check`, knowledge import.

Run: .venv/bin/python bench/foundation.py   (prints numbers; judges nothing)
"""

from __future__ import annotations

import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from frameplan.knowledge.importers import import_directory
from frameplan.knowledge.lexicon import load_lexicon
from frameplan.knowledge.resources import knowledge_dir
from frameplan.knowledge.store import KnowledgeStore

RUNS = 5


def _median_seconds(fn, runs: int = RUNS) -> tuple[float, float, float]:
    times = []
    for _ in range(runs):
        started = time.perf_counter()
        fn()
        times.append(time.perf_counter() - started)
    return min(times), statistics.median(times), max(times)


def main() -> None:
    _, info = load_lexicon()  # make sure the cache exists
    print(f"lexicon cache: {info.cache_path} ({info.cache_path.stat().st_size / 1e3:.0f} kB)")
    lo, med, hi = _median_seconds(lambda: load_lexicon())
    print(f"load_lexicon() from cache, in process: median {med:.3f} s (min {lo:.3f}, "
          f"max {hi:.3f}) over {RUNS} runs")
    cli = [str(Path(sys.executable).with_name("frameplan")), "data", "check"]
    lo, med, hi = _median_seconds(lambda: subprocess.run(cli, check=True, capture_output=True))
    print(f"`frameplan data check` whole process (cached): median {med:.2f} s "
          f"(min {lo:.2f}, max {hi:.2f})")
    directory = knowledge_dir()
    if directory is None:
        print("no knowledge directory found: import not measured")
        return
    with tempfile.TemporaryDirectory() as tmp, KnowledgeStore(Path(tmp) / "kb.sqlite") as store:
        started = time.perf_counter()
        reports = import_directory(store, directory)
        first = time.perf_counter() - started
        for r in reports:
            print(f"import {r.format:<16} {r.tasks:>5} tasks {r.counts['titles']:>5} titles "
                  f"{r.help:>5} help  {r.seconds:.2f} s")
        started = time.perf_counter()
        again = import_directory(store, directory)
        second = time.perf_counter() - started
        print(f"import all of {directory}: {first:.2f} s; re-import {second:.2f} s "
              f"(unchanged: {all(r.unchanged for r in again)})")


if __name__ == "__main__":
    main()
