"""Test 2 analogue: desires met through the Help knowledge, round by round (the paper's
Table 7).

A desire is planned when one of its help tasks is (SolveHelp): directly by GeneratePlans
(the *Help* row: every step of the plan has depth 1) or through the decompositions and
equivalent tasks of the Tasks/Steps knowledge (*Help+Tasksteps*: all planned desires).
Two sets of desires, planned by the ``extended`` robot in the household world:

- ``conceptnet``: the household subset of ConceptNet's CausesDesire pairs (the rule is
  ``household_pair``); each distinct state is a desire, its help tasks are all the store
  holds for it;
- ``curated``: the distinct desires of frameplan's own ``household_help.tsv``.

Desires are split deterministically by their text (``virtualhome.split_of``).
"""

from __future__ import annotations

import logging
import tempfile
import time
from collections import Counter
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

from frameplan.errors import FrameplanError
from frameplan.eval.planners import CachingParser, RoundPlanners, evaluation_store
from frameplan.eval.report import check_names, rounds_table, split_parts
from frameplan.eval.tasks import ERROR, compact_outcomes, frame_of
from frameplan.eval.virtualhome import split_of
from frameplan.knowledge.action_model import load_action_model
from frameplan.knowledge.hypernyms import Hypernyms
from frameplan.knowledge.importers.conceptnet import read_conceptnet
from frameplan.knowledge.importers.omics import read_omics
from frameplan.knowledge.kb import kb_directory
from frameplan.knowledge.records import HelpRecord
from frameplan.knowledge.reframenet import ReFrameNet
from frameplan.knowledge.text import normalize
from frameplan.planning.global_plan import FAILURE_KINDS, ROUNDS
from frameplan.planning.world import World

log = logging.getLogger(__name__)

SETS = ("conceptnet", "curated")
CONCEPTNET = "conceptnet100k_all.tsv"
ROBOT = "extended"
#: Planner limits (PlannerConfig fields): the household world is large and the help
#: knowledge wide, so each local plan gets 2 s and each desire 40 sub-tasks (the defaults
#: are 10 s and 200).
LIMITS = {"timeout": 2.0, "budget": 40}
#: Taxonomy classes of things found in a home; ``Object`` and ``Location`` are not among
#: them, since every noun and every place is one of those.
HOUSEHOLD_CLASSES = frozenset({
    "Holdable_Obj", "Containable_Obj", "Supportable_Obj", "Openable_Obj", "Switchable_Obj",
    "Food", "Drink", "Medicine", "Toy", "Dishware", "Clothing", "Furniture", "Appliance",
    "Door", "Room", "Person", "Animal"})


@dataclass(frozen=True)
class Verdict:
    household: bool
    reason: str
    frame: str | None = None


def household_pair(task: str, parser, library: ReFrameNet) -> Verdict:
    """Whether a ConceptNet CausesDesire pair (state → wanted action) is about the home.

    The wanted action is parsed as an instruction. It is in the household subset when
    (1) it evokes a frame and the first frame has a Re-FrameNet definition with conditions
    (an entry marked unsupported, such as Killing or Commerce_buy, says the robot must not
    or cannot act, so its pairs are outside the robot's household), and (2) every thing the
    action names, each filled frame element, is a household thing: the noun's taxonomy
    classes include one of ``HOUSEHOLD_CLASSES``, not only ``Object`` or ``Location`` (a
    vital sign and information are not household things; a cup, a bed and a friend are).
    An action that names nothing ("relax", "rest") passes (2). The taxonomy decides, with
    its errors: WordNet's first household sense of "market" is its customers, a Person.
    """
    parsed = parser.parse(task)
    if not parsed.frames:
        return Verdict(False, "no frame")
    frame = parsed.frames[0]
    if frame.frame not in library.by_frame:
        return Verdict(False, "frame without a Re-FrameNet definition", frame.frame)
    if library.for_frame(frame.frame).unsupported:
        return Verdict(False, "frame marked unsupported", frame.frame)
    for element in frame.elements:
        head = parsed.texts[0][element.head[0]:element.head[1]].lower()
        classes = parser.taxonomy.classes_of(head) | {element.cls}
        if not classes & HOUSEHOLD_CLASSES:
            return Verdict(False, f"{element.name} '{element.text}' is no household thing",
                           frame.frame)
    return Verdict(True, "household", frame.frame)


def conceptnet_pairs(directory: str | Path) -> list[HelpRecord]:
    """ConceptNet's CausesDesire pairs, as the importer reads them."""
    return [r for r in read_conceptnet(Path(directory) / CONCEPTNET)
            if isinstance(r, HelpRecord) and r.relation == "CausesDesire"]


def household_subset(pairs: Sequence[HelpRecord], parser, library: ReFrameNet
                     ) -> tuple[list[HelpRecord], Counter]:
    """The household pairs and the count of verdict reasons over all pairs."""
    kept, reasons = [], Counter()
    for pair in pairs:
        verdict = household_pair(pair.task, parser, library)
        reasons["a thing it names is no household thing" if "'" in verdict.reason
                else verdict.reason] += 1
        if verdict.household:
            kept.append(pair)
    return kept, reasons


def curated_desires() -> list[str]:
    """The distinct desires of the shipped household help table, in file order."""
    seen: dict[str, str] = {}
    for record in read_omics(kb_directory() / "household_help.tsv", table="help"):
        seen.setdefault(normalize(record.desire), record.desire)
    return list(seen.values())


@dataclass(frozen=True)
class DesireOutcome:
    desire: str
    set: str
    split: str
    round: str
    planned: bool
    direct: bool  # met by a help task planned directly (the Help row)
    failure: str | None
    message: str
    help_task: str | None  # the help task that planned
    failed_frame: str | None
    actions: int  # of the plan that met it (0: the world is already as its help task leaves it)
    seconds: float


def plan_desire(planner, desire: str, name: str, round_name: str) -> DesireOutcome:
    started = time.perf_counter()
    split = split_of(desire)
    try:
        plan = planner.plan(desire, kind="desire")
    except (FrameplanError, ValueError, IndexError, KeyError) as exc:
        log.warning("%s: %s: %s", desire, type(exc).__name__, exc)
        return DesireOutcome(desire, name, split, round_name, False, False, ERROR,
                             f"{type(exc).__name__}: {exc}", None, None, 0,
                             time.perf_counter() - started)
    direct = plan.ok and all(s.depth <= 1 for s in plan.steps)
    failed = next((s for s in reversed(plan.steps) if s.failure is not None), None)
    source = plan.steps[0].source if plan.ok and plan.steps else ""
    help_task = source.split("→ '", 1)[1].split("'", 1)[0] if "→ '" in source else None
    return DesireOutcome(desire, name, split, round_name, plan.ok, direct,
                         None if plan.ok else plan.failure.kind,
                         "" if plan.ok else plan.failure.message, help_task,
                         frame_of(failed.meta_task) if failed else None,
                         len(plan.actions) if plan.ok else 0, plan.seconds)


def evaluate_desires(knowledge: str | Path, parser, library: ReFrameNet, household: World, *,
                     sets: Sequence[str] = SETS, rounds: Sequence[str] = ROUNDS,
                     splits: Sequence[str] = ("dev", "test"), limit: int | None = None,
                     progress: Callable[..., Iterable] | None = None) -> dict:
    """Plan the desires of ``sets`` in each round; the rows of Table 7 per set and split,
    the household subset's counts, and every outcome."""
    check_names(sets, SETS, "desire set")
    check_names(rounds, ROUNDS, "round")
    started = time.perf_counter()
    parser = CachingParser(parser)
    subset_info: dict = {}
    desires: dict[str, list[str]] = {}
    if "conceptnet" in sets:
        pairs = conceptnet_pairs(knowledge)
        kept, reasons = household_subset(pairs, parser, library)
        states = list(dict.fromkeys(p.desire for p in kept))
        subset_info = {"pairs": len(pairs), "states": len({p.desire for p in pairs}),
                       "household_pairs": len(kept), "household_states": len(states),
                       "reasons": dict(reasons.most_common())}
        desires["conceptnet"] = states
    if "curated" in sets:
        desires["curated"] = curated_desires()
    outcomes: list[DesireOutcome] = []
    timings: dict[str, float] = {}
    with tempfile.TemporaryDirectory(prefix="frameplan-eval-") as tmp:
        store = evaluation_store(Path(tmp) / "kb.sqlite", knowledge)
        try:
            planners = RoundPlanners(parser, store, library, load_action_model(ROBOT),
                                     household, Hypernyms(), **LIMITS)
            for name in sets:
                todo = [d for d in desires[name] if split_of(d) in splits][:limit]
                for round_name in rounds:
                    t0 = time.perf_counter()
                    run = todo if progress is None else progress(
                        todo, desc=f"{name} {round_name}", unit="desire")
                    for desire in run:
                        outcomes.append(plan_desire(planners[round_name], desire, name,
                                                    round_name))
                    timings[f"{name}/{round_name}"] = round(time.perf_counter() - t0, 2)
        finally:
            store.close()
    results = summarize(outcomes)
    results["household_subset"] = subset_info
    results["config"] = {"sets": list(sets), "rounds": list(rounds), "splits": list(splits),
                         "limit": limit, "robot": ROBOT, "world": household.path,
                         "limits": LIMITS,
                         "split_rule": "SHA-1 of the lower-cased desire, first byte mod 5: "
                                       "0 is dev, else test"}
    results["seconds"] = {"total": round(time.perf_counter() - started, 1), **timings}
    results["outcomes"] = compact_outcomes(outcomes, last=rounds[-1])
    return results


def summarize(outcomes: Sequence[DesireOutcome]) -> dict:
    out: dict[str, dict] = {}
    groups: dict[tuple[str, str], list[DesireOutcome]] = {}
    for o in outcomes:
        groups.setdefault((o.set, o.split), []).append(o)
    for (name, split), group in sorted(groups.items()):
        rounds = {}
        for round_name in ROUNDS:
            rows = [o for o in group if o.round == round_name]
            if not rows:
                continue
            n = len(rows)
            planned = sum(o.planned for o in rows)
            failures = Counter(o.failure for o in rows if o.failure)
            rounds[round_name] = {
                "n": n, "help": sum(o.direct for o in rows), "help_tasksteps": planned,
                "percent": round(100 * planned / n, 2) if n else 0.0,
                "no_action": sum(1 for o in rows if o.planned and o.actions == 0),
                "failures": {k: failures.get(k, 0) for k in (*FAILURE_KINDS, ERROR)},
                "seconds": round(sum(o.seconds for o in rows), 2)}
        out.setdefault(name, {})[split] = {"rounds": rounds}
    return {"sets": out}


_SET_NAMES = {"conceptnet": "household ConceptNet CausesDesire states",
              "curated": "frameplan's curated desires"}


def desires_markdown(results: dict, split: str = "test") -> str:
    lines = []
    for name, _part, rounds, n in split_parts(results, split):
        lines += [f"### {_SET_NAMES[name]}, {split} split ({n} desires)", "",
                  *rounds_table("Test 2", rounds, [("Help", "help"),
                                                   ("Help+Tasksteps", "help_tasksteps")]),
                  ""]
        last_name, last = list(rounds.items())[-1]
        failed = {k: v for k, v in last["failures"].items() if v}
        if failed:
            lines += [f"Failures in {last_name}: " + ", ".join(
                f"{k} {v}" for k, v in failed.items()) + ".", ""]
        if last.get("no_action"):
            lines += [f"Of the {last['help_tasksteps']} met in {last_name}, "
                      f"{last['no_action']} need no action: in the household world the goal "
                      "of their help task holds already.", ""]
    return "\n".join(lines)
