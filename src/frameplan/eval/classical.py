"""Check a PDDL export with independent tools: the ``pddl`` library and Fast Downward.

Both are development dependencies (requirements.in), used by the tests and
bench/local_planner.py, never by the planner. ``pddl`` (a PDDL 3.1 parser) must read the
domain and problem; Fast Downward (shipped as a binary inside the ``up-fast-downward``
wheel, run as its own process on the files) must find a plan. Its search is A* with the
blind heuristic: optimal for unit costs and sound with derived predicates and conditional
effects, so its plan length can be compared with clingo's.
"""

from __future__ import annotations

import importlib.util
import re
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

from frameplan.planning.pddl import PddlTask

#: Fast Downward's optimal search configuration.
SEARCH = "astar(blind())"


@dataclass(frozen=True)
class ClassicalResult:
    """Fast Downward's answer: the plan (lower-case action strings) or why there is none."""

    status: str  # "planned", "unsolvable", "timeout" or "error"
    plan: tuple[str, ...] = ()
    seconds: float = 0.0  # the search component's total time
    wall: float = 0.0  # translator and search, as processes
    message: str = ""


def parse(task: PddlTask):
    """(domain, problem) as the ``pddl`` library reads them; its errors propagate."""
    from pddl.parser.domain import DomainParser
    from pddl.parser.problem import ProblemParser, ProblemTransformer

    class _Transformer(ProblemTransformer):
        # pddl 0.5.1 checks a problem's goal against the requirements of an empty
        # domain; give it the problem's own :requirements
        def requirements(self, args):
            key, found = super().requirements(args)
            self._domain_transformer._extended_requirements = set(found)
            return key, found

        # ... and lets a goal's (exists (?v) ...) reach the domain rules for variables
        def typed_list_variable(self, args):
            return self._domain_transformer.typed_list_variable(args)

    class _Parser(ProblemParser):
        transformer_cls = _Transformer

    return DomainParser()(task.domain), _Parser()(task.problem)


def fast_downward() -> Path:
    """The Fast Downward driver script of the installed ``up-fast-downward`` wheel."""
    spec = importlib.util.find_spec("up_fast_downward")
    if spec is None or not spec.submodule_search_locations:
        raise RuntimeError("up-fast-downward is not installed (./dev setup installs it)")
    return Path(next(iter(spec.submodule_search_locations))) / "downward" / "fast-downward.py"


def solve(task: PddlTask, timeout: float = 60.0, search: str = SEARCH) -> ClassicalResult:
    """Run Fast Downward on the exported files in a scratch directory."""
    with tempfile.TemporaryDirectory(prefix="frameplan-fd-") as tmp:
        root = Path(tmp)
        (root / "domain.pddl").write_text(task.domain, encoding="utf-8")
        (root / "problem.pddl").write_text(task.problem, encoding="utf-8")
        started = time.perf_counter()
        try:
            run = subprocess.run(
                [sys.executable, str(fast_downward()), "--plan-file", "plan.txt",
                 "--overall-time-limit", f"{max(1, int(timeout))}s", "domain.pddl",
                 "problem.pddl", "--search", search],
                cwd=root, capture_output=True, text=True, timeout=timeout + 30)
        except subprocess.TimeoutExpired:
            return ClassicalResult("timeout", wall=time.perf_counter() - started)
        wall = time.perf_counter() - started
        found = re.findall(r"Search time: ([0-9.]+)s", run.stdout)
        seconds = float(found[-1]) if found else 0.0
        plan_file = root / "plan.txt"
        if plan_file.exists():
            steps = tuple(line.strip()[1:-1] for line in plan_file.read_text().splitlines()
                          if line.startswith("("))
            return ClassicalResult("planned", steps, seconds, wall)
        # Fast Downward's exit codes: 11 provably unsolvable, 12 search space exhausted
        if run.returncode in (11, 12):
            return ClassicalResult("unsolvable", (), seconds, wall)
        if run.returncode in (22, 23, 24):  # out of time or memory
            return ClassicalResult("timeout", (), seconds, wall)
        return ClassicalResult("error", (), seconds, wall,
                               (run.stdout + run.stderr).strip()[-2000:])
