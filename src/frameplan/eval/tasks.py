"""Test 1 analogue: tasks with their steps planned by the global planner, round by round.

The paper's Test 1 plans each task of the OMICS Tasks/Steps table in four rounds (Table 6:
AM, FN, SMR_0, SMR_1), counts the tasks planned from their own steps (Tasksteps) and in all
(Tasksteps+, also through other tasks of the knowledge), breaks the failures down (Table 8)
and shows how the planned tasks grow as Re-FrameNet frames are added (Figure 6). Here the
tasks are:

- ``virtualhome``: the distinct language-planner examples (VirtualHome tasks with steps in
  English), each planned by the ``virtualhome`` robot in the world built from its own
  program; those whose program has a gold goal are also *verified*: the plan is run and the
  goal checked on the final state (``eval/virtualhome.py``);
- ``conceptnet``: ConceptNet tasks with two or more subevents (the harder set: their steps
  are loose commonsense phrases), planned by the ``extended`` robot in the household world.

A task's own steps have depth 1 in the plan; a plan that needed another task of the
knowledge for some step (a decomposition or an equivalent task) has deeper steps. Tasks are
split deterministically by title (``virtualhome.split_of``): tune on dev, report test.
"""

from __future__ import annotations

import logging
import tempfile
import time
from collections import Counter
from collections.abc import Callable, Iterable, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path

from frameplan.errors import FrameplanError
from frameplan.eval import virtualhome as vh
from frameplan.eval.planners import CachingParser, RoundPlanners, evaluation_store
from frameplan.eval.report import check_names, rounds_table, save_figure, split_parts
from frameplan.knowledge.action_model import load_action_model
from frameplan.knowledge.hypernyms import Hypernyms
from frameplan.knowledge.importers.conceptnet import read_conceptnet
from frameplan.knowledge.importers.virtualhome import templates
from frameplan.knowledge.records import TaskRecord
from frameplan.knowledge.reframenet import ReFrameNet
from frameplan.planning.global_plan import FAILURE_KINDS, ROUNDS, GlobalPlan
from frameplan.planning.goal_check import check_goal
from frameplan.planning.world import World

log = logging.getLogger(__name__)

SETS = ("virtualhome", "conceptnet")
WORDINGS = ("as-written", "articles")
CONCEPTNET = "conceptnet100k_all.tsv"
#: The robot and world each set is planned with.
ROBOTS = {"virtualhome": "virtualhome", "conceptnet": "extended"}
#: Planner limits per set (PlannerConfig fields): ConceptNet's loose steps send the search
#: through many equivalent tasks in a large world, so there each local plan gets 1 s, each
#: task 20 sub-tasks and each step 3 alternatives (the defaults are 10 s, 200 and 6).
LIMITS: dict[str, dict] = {"virtualhome": {}, "conceptnet": {"timeout": 1.0, "budget": 20,
                                                               "max_alternatives": 3}}
ERROR = "error"  # the planner raised: counted, never hidden


@dataclass(frozen=True)
class TaskItem:
    key: str
    set: str
    title: str
    steps: tuple[str, ...]
    split: str
    source: vh.VirtualHomeTask | None = None  # a VirtualHome task's script and program


@dataclass(frozen=True)
class TaskOutcome:
    """One task in one round."""

    key: str
    set: str
    split: str
    round: str
    planned: bool
    own_steps: bool  # planned from its own steps alone (Tasksteps)
    failure: str | None  # a FAILURE_KINDS value, or ERROR
    message: str
    frames: tuple[str, ...]  # Re-FrameNet frames the plan solved with the local planner
    failed_frame: str | None  # the frame of the step that failed
    verified: bool | None  # the gold goal held after the plan (None: not checked)
    actions: int
    seconds: float


# -- the task sets -------------------------------------------------------------------------


def articles_wording(step: vh.ScriptStep) -> str:
    """A script line in English with "the" before each object's plain noun ("walk to the
    kitchen", "grab the pants" for ``[Grab] <clothes_pants>``): the language-planner
    template with articles, for a parser trained on written English."""
    objs = ["the " + vh.noun_of(vh.base_name(o)).replace("_", " ") for o in step.objects]
    template = templates().get(step.action, {}).get(str(len(objs)))
    return template.format(*objs) if template else " ".join([step.action.lower(), *objs])


def virtualhome_items(directory: str | Path, wording: str = "as-written") -> list[TaskItem]:
    if wording not in WORDINGS:
        raise ValueError(f"unknown wording {wording!r}; wordings are {', '.join(WORDINGS)}")
    items = []
    for task in vh.read_tasks(directory):
        steps = task.steps if wording == "as-written" else tuple(
            articles_wording(s) for s in task.script)
        items.append(TaskItem(task.key, "virtualhome", task.title, steps, task.split, task))
    return items


def conceptnet_items(directory: str | Path) -> list[TaskItem]:
    """ConceptNet tasks with at least two steps, in the importer's order (prerequisites,
    first subevent, subevents, last subevent)."""
    items = []
    for record in read_conceptnet(Path(directory) / CONCEPTNET):
        if isinstance(record, TaskRecord) and len(record.steps) >= 2:
            items.append(TaskItem(f"cn-{record.line}", "conceptnet", record.title,
                                  tuple(s.text for s in record.steps),
                                  vh.split_of(record.title)))
    return items


# -- planning one task ---------------------------------------------------------------------


def frame_of(meta_task: str | None) -> str | None:
    """``walk-Self_motion`` → ``Self_motion`` (meta-task names end in their frame)."""
    return meta_task.rpartition("-")[2] if meta_task else None


def outcome(item: TaskItem, round_name: str, plan: GlobalPlan, verified: bool | None
            ) -> TaskOutcome:
    own = plan.ok and all(s.depth <= 1 for s in plan.steps)
    frames = tuple(sorted({frame_of(s.meta_task) for s in plan.steps
                           if s.primitive is None and s.meta_task and s.failure is None
                           and s.actions} - {None})) if plan.ok else ()
    failed = next((s for s in reversed(plan.steps) if s.failure is not None), None)
    return TaskOutcome(item.key, item.set, item.split, round_name, plan.ok, own,
                       None if plan.ok else plan.failure.kind,
                       "" if plan.ok else plan.failure.message, frames,
                       frame_of(failed.meta_task) if failed else None, verified,
                       len(plan.actions), plan.seconds)


def plan_item(planner, item: TaskItem, round_name: str, world: World,
              goals: dict[str, vh.GoldGoal]) -> TaskOutcome:
    started = time.perf_counter()
    try:
        plan = planner.plan_task(item.title, item.steps, world, source=item.key)
    except (FrameplanError, ValueError, IndexError, KeyError) as exc:
        log.warning("%s (%s): %s: %s", item.key, item.title, type(exc).__name__, exc)
        return TaskOutcome(item.key, item.set, item.split, round_name, False, False, ERROR,
                           f"{type(exc).__name__}: {exc}", (), None, None, 0,
                           time.perf_counter() - started)
    verified = None
    program = item.source.program if item.source else None
    if plan.ok and program in goals:
        spec = vh.goal_spec(goals[program], world)
        if spec.checkable:
            verified = check_goal(spec, plan.final_state, world, plan.actions).ok
    return outcome(item, round_name, plan, verified)


# -- the run -------------------------------------------------------------------------------


def evaluate_tasks(knowledge: str | Path, parser, library: ReFrameNet, household: World, *,
                   sets: Sequence[str] = SETS, rounds: Sequence[str] = ROUNDS,
                   splits: Sequence[str] = ("dev", "test"), wording: str = "as-written",
                   limit: int | None = None,
                   progress: Callable[..., Iterable] | None = None) -> dict:
    """Plan every task of ``sets`` in ``splits`` in each round with the semantic ``parser``
    and the Re-FrameNet ``library``; ConceptNet tasks in the ``household`` world. Results as
    a dict (see ``summarize``) with every outcome."""
    check_names(sets, SETS, "task set")
    check_names(rounds, ROUNDS, "round")
    started = time.perf_counter()
    knowledge = Path(knowledge)
    parser = CachingParser(parser)
    hypernyms = Hypernyms()
    goals = vh.read_gold_goals(knowledge / vh.GOALS)
    affordances = vh.read_affordances(knowledge / vh.AVAILABLE)
    outcomes: list[TaskOutcome] = []
    timings: dict[str, float] = {}
    with tempfile.TemporaryDirectory(prefix="frameplan-eval-") as tmp:
        store = evaluation_store(Path(tmp) / "kb.sqlite", knowledge)
        try:
            for name in sets:
                items = virtualhome_items(knowledge, wording) if name == "virtualhome" \
                    else conceptnet_items(knowledge)
                items = [i for i in items if i.split in splits][:limit]
                worlds = _worlds(items, affordances, household)
                planners = RoundPlanners(parser, store, library,
                                         load_action_model(ROBOTS[name]), household,
                                         hypernyms, **LIMITS[name])
                for round_name in rounds:
                    t0 = time.perf_counter()
                    planner = planners[round_name]
                    run = items if progress is None else progress(
                        items, desc=f"{name} {round_name}", unit="task")
                    for item in run:
                        outcomes.append(plan_item(planner, item, round_name,
                                                  worlds[item.key], goals))
                    timings[f"{name}/{round_name}"] = round(time.perf_counter() - t0, 2)
        finally:
            store.close()
    results = summarize(outcomes, library)
    results["config"] = {"sets": list(sets), "rounds": list(rounds), "splits": list(splits),
                         "wording": wording, "limit": limit,
                         "robots": {s: ROBOTS[s] for s in sets},
                         "limits": {s: LIMITS[s] for s in sets},
                         "worlds": {"virtualhome": "built from each task's program",
                                    "conceptnet": "household.json"},
                         "split_rule": "SHA-1 of the lower-cased title, first byte mod 5: "
                                       "0 is dev, else test"}
    results["seconds"] = {"total": round(time.perf_counter() - started, 1), **timings}
    results["outcomes"] = compact_outcomes(outcomes, last=rounds[-1])
    return results


def compact_outcomes(outcomes: Sequence, last: str) -> dict:
    """Outcomes as a table (field names, then one row each), the failure message kept for
    the last round only (shortened), so the JSON stays small enough to keep in docs/."""
    rows = []
    fields: list[str] = []
    for o in outcomes:
        row = asdict(o)
        if row.get("message") and row["round"] != last:
            row["message"] = ""
        if row.get("message"):
            row["message"] = row["message"][:160]
        if "seconds" in row:
            row["seconds"] = round(row["seconds"], 3)
        fields = list(row)
        rows.append([list(v) if isinstance(v, tuple) else v for v in row.values()])
    return {"fields": fields, "rows": rows}


def write_json(path: str | Path, results: dict) -> Path:
    """The results as JSON: the summary indented, the outcome table one row a line."""
    import json

    head = {k: v for k, v in results.items() if k != "outcomes"}
    text = json.dumps(head, indent=1)
    table = results.get("outcomes")
    if table is not None:
        rows = ",\n".join(json.dumps(r) for r in table["rows"])
        text = (text[:-2] + ',\n "outcomes": {"fields": ' + json.dumps(table["fields"])
                + ', "rows": [\n' + rows + "\n]}\n}")
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text + "\n", encoding="utf-8")
    return path


def outcome_dicts(results: dict) -> list[dict]:
    """The outcomes of a results dict as one dict each."""
    table = results["outcomes"]
    return [dict(zip(table["fields"], row, strict=True)) for row in table["rows"]]


def _worlds(items: Sequence[TaskItem], affordances: vh.Affordances, household: World
            ) -> dict[str, World]:
    worlds = {}
    for item in items:
        if item.source is not None:
            worlds[item.key] = vh.world_from_script(item.source.script, affordances,
                                                    name=item.key)
        else:
            worlds[item.key] = household
    return worlds


# -- summaries -----------------------------------------------------------------------------


def summarize(outcomes: Sequence[TaskOutcome], library: ReFrameNet | None = None) -> dict:
    """Per set and split: the rows of Table 6 by round, the failure kinds of Table 8, the
    verified share, and the frames-added curve of Figure 6 (SMR_1)."""
    groups: dict[tuple[str, str], list[TaskOutcome]] = {}
    for o in outcomes:
        groups.setdefault((o.set, o.split), []).append(o)
    out: dict[str, dict] = {}
    order = {name: i for i, name in enumerate(SETS)}
    for (name, split), group in sorted(groups.items(), key=lambda kv: (order[kv[0][0]],
                                                                         kv[0][1])):
        by_round: dict[str, dict] = {}
        for round_name in ROUNDS:
            rows = [o for o in group if o.round == round_name]
            if rows:
                by_round[round_name] = table_rows(rows)
        last = [o for o in group if o.round == "SMR_1"] or \
            [o for o in group if o.round == list(by_round)[-1]]
        out.setdefault(name, {})[split] = {
            "rounds": by_round, "curve": frames_curve(last),
            "failing_frames": failing_frames(last)}
    return {"sets": out}


def table_rows(rows: Sequence[TaskOutcome]) -> dict:
    n = len(rows)
    planned = sum(o.planned for o in rows)
    own = sum(o.own_steps for o in rows)
    failures = Counter(o.failure for o in rows if o.failure)
    checked = [o for o in rows if o.verified is not None]
    correct = sum(o.verified for o in checked)
    return {
        "n": n, "tasksteps": own, "tasksteps_plus": planned,
        "percent": round(100 * planned / n, 2) if n else 0.0,
        "failures": {k: failures.get(k, 0) for k in (*FAILURE_KINDS, ERROR)},
        "verified": {"checked": len(checked), "correct": correct,
                     "percent": round(100 * correct / len(checked), 2) if checked else None},
        "seconds": round(sum(o.seconds for o in rows), 2),
    }


def frames_curve(rows: Sequence[TaskOutcome]) -> list[dict]:
    """Tasks planned as Re-FrameNet frames are added, most used first: point k counts the
    planned tasks whose plans use only the first k frames (point 0: primitives only)."""
    planned = [set(o.frames) for o in rows if o.planned]
    uses = Counter(f for frames in planned for f in frames)
    order = [f for f, _ in sorted(uses.items(), key=lambda kv: (-kv[1], kv[0]))]
    points = [{"frames": 0, "frame": None, "planned": sum(1 for s in planned if not s)}]
    have: set[str] = set()
    for k, frame in enumerate(order, 1):
        have.add(frame)
        points.append({"frames": k, "frame": frame,
                       "planned": sum(1 for s in planned if s <= have)})
    return points


def failing_frames(rows: Sequence[TaskOutcome], top: int = 12) -> dict[str, list]:
    """For each failure kind, the frames of the failing steps, most frequent first."""
    out: dict[str, Counter] = {}
    for o in rows:
        if o.failure:
            out.setdefault(o.failure, Counter())[o.failed_frame or "(no frame)"] += 1
    return {k: c.most_common(top) for k, c in sorted(out.items())}


# -- reports -------------------------------------------------------------------------------

_SET_NAMES = {"virtualhome": "VirtualHome tasks (language-planner steps)",
              "conceptnet": "ConceptNet subevent tasks (harder set)"}
_FAILURE_NAMES = {"parse": "Parse failure (no frame)", "rfn": "RFN failure (no usable "
                  "definition)", "global": "Global planning failure", "local": "Local "
                  "planning failure", "grounding": "Grounding failure (a role denotes "
                  "nothing)", ERROR: "Planner error"}


def tasks_markdown(results: dict, split: str = "test") -> str:
    lines = []
    config = results["config"]
    for name, part, rounds, n in split_parts(results, split):
        lines += [f"### {_SET_NAMES[name]}, {split} split ({n} tasks, robot "
                  f"`{config['robots'][name]}`)", "",
                  *rounds_table("Test 1", rounds, [("Tasksteps", "tasksteps"),
                                                   ("Tasksteps+", "tasksteps_plus")])]
        if any(r["verified"]["checked"] for r in rounds.values()):
            lines.append("| Verified correct (%) | " + " | ".join(
                f"{r['verified']['percent']:.2f} ({r['verified']['correct']}/"
                f"{r['verified']['checked']})" if r["verified"]["checked"] else "–"
                for r in rounds.values()) + " |")
        last_name, last = list(rounds.items())[-1]
        failed = n - last["tasksteps_plus"]
        lines += ["", f"Failures in {last_name} (Table 8):", "",
                  "| failure | tasks | % of failures | most frequent frames |",
                  "| --- | --- | --- | --- |"]
        for kind, count in last["failures"].items():
            if count:
                frames = ", ".join(f"{f} ({c})" for f, c in
                                   part["failing_frames"].get(kind, [])[:5])
                lines.append(f"| {_FAILURE_NAMES[kind]} | {count} | "
                             f"{100 * count / max(1, failed):.1f} | {frames} |")
        lines.append("")
    return "\n".join(lines)


def plot_curves(runs: Sequence[tuple[str, dict]], path: str | Path, split: str = "test"
                ) -> Path:
    """Figure 6 analogue: planned tasks against Re-FrameNet frames added, one line per set
    of each ``(label, results)`` run."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.ticker import MaxNLocator

    fig, ax = plt.subplots(figsize=(6.8, 4.0), dpi=110)
    for label, results in runs:
        for name, splits in results["sets"].items():
            part = splits.get(split)
            if not part:
                continue
            curve = part["curve"]
            n = next(iter(part["rounds"].values()))["n"]
            ys = [100 * p["planned"] / n for p in curve]
            ax.plot([p["frames"] for p in curve], ys, marker="o", markersize=3,
                    label=f"{name}{', ' + label if name == 'virtualhome' else ''} ({n} tasks)")
            for p, y in zip(curve[1:5], ys[1:5], strict=False):
                ax.annotate(p["frame"], (p["frames"], y), fontsize=6, rotation=25,
                            xytext=(2, 3), textcoords="offset points")
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.set_xlabel("Re-FrameNet frames added, most used first (0: primitive actions only)")
    ax.set_ylabel("tasks planned (%)")
    ax.set_title(f"Test 1, {split} split: planned tasks as frames are added (SMR_1)",
                 fontsize=10)
    ax.legend(fontsize=7)
    return save_figure(fig, path)
