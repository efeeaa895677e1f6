"""Local planner benchmark: clingo's planning time on generated problems, and their PDDL
exports checked with the pddl library and Fast Downward.

Problems are generated deterministically (--seed) from the shipped worlds and robots: a
start state reached by a few random applicable actions from the world's initial state,
a meta-task (Taking, Placing, Bringing, Cause_motion, Motion, Locating, Closure by open.v
or close.v, Giving, Change_operational_state by turn on.v or turn off.v, Filling,
Cotheme) and random role bindings of the right classes. A problem is kept when clingo
finds a plan of 1-10 actions. For each kept problem:

- clingo: planning time of ``plan_local`` (grounding, solving, replay in the simulator),
  wall clock and the process's CPU time (robust when other jobs share the cores), the
  median of --repeat runs, with the focus (the default) and once on the whole world (the
  plan lengths must agree);
- PDDL: the export of the focused problem (``frameplan pddl --focus``), parsed by the
  ``pddl`` library and solved by Fast Downward (A*, blind heuristic: optimal); its plan
  must have clingo's length and replay in frameplan's simulator. Whole-world exports are
  solved too for the small worlds (in home.json, 95 entities, blind search runs out of
  time).

    .venv/bin/python bench/local_planner.py [--problems 240] [--seed 5] [--repeat 3]
"""

from __future__ import annotations

import argparse
import random
import statistics
import sys
import time
from collections import Counter, defaultdict
from dataclasses import dataclass
from pathlib import Path

from frameplan.api import load_library
from frameplan.eval.classical import parse, solve
from frameplan.knowledge.action_model import ANY, load_action_model
from frameplan.knowledge.vocabulary import PLACEMENTS
from frameplan.planning.focus import focus
from frameplan.planning.goal import ground
from frameplan.planning.local import plan_local
from frameplan.planning.pddl import export
from frameplan.planning.plan import Action
from frameplan.planning.semantics import applicable, apply, facts, typed
from frameplan.planning.simulator import achieved, simulate
from frameplan.planning.world import load_world

WORLDS = Path(__file__).resolve().parents[1] / "src/frameplan/knowledge/data/worlds"
SMALL = ("kitchen", "toys", "headache")
BUCKETS = ((1, 2), (3, 4), (5, 6), (7, 8), (9, 10))


@dataclass
class Problem:
    world: str
    robot: str
    meta: str
    lu: str | None
    roles: dict
    walk: tuple[Action, ...]


def _of(world, *types):
    return [e.id for e in world.entities if any(t in e.types for t in types)]


def _holder(state, obj):
    return next((a[2 - PLACEMENTS[a[0]]] for a in state
                 if a[0] in ("in", "on") and a[1] == obj), None)


def _roles(rng, template, world, state):
    """Role bindings for one template, or None when the world has nothing that fits."""
    things = [e.id for e in world.entities if "room" not in e.types]
    holdable, persons = _of(world, "holdable"), _of(world, "person")
    places = _of(world, "container", "support", "room")
    pick = rng.choice
    if template in ("take-Taking",):
        theme = pick(holdable)
        source = _holder(state, theme)
        return {"Theme": theme, **({"Source": source} if source else {})}
    if template in ("put-Placing", "move-Cause_motion"):
        theme = pick(holdable)
        source = _holder(state, theme)
        goals = [p for p in places if p != theme and p != source]
        return {"Theme": theme, "Goal": pick(goals),
                **({"Source": source} if source and template != "put-Placing" else {})}
    if template == "bring-Bringing":
        theme = pick(holdable)
        source = _holder(state, theme)
        return {"Theme": theme, "Goal": pick([*persons, *_of(world, "support")]),
                **({"Source": source} if source else {})}
    if template in ("go-Motion",):
        return {"Goal": pick([e.id for e in world.entities])}
    if template == "find-Locating":
        return {"Sought_entity": pick(things)}
    if template == "open-Closure":
        return {"Containing_object": pick(_of(world, "openable"))} if _of(world, "openable") \
            else None
    if template == "give-Giving":
        return {"Theme": pick(holdable), "Recipient": pick(persons)} if persons else None
    if template == "turn_on-Change_operational_state":
        devices = _of(world, "switchable")
        return {"Device": pick(devices)} if devices else None
    if template == "fill-Filling":
        return {"Goal": pick(_of(world, "container"))}
    if template == "follow-Cotheme":
        return {"Cotheme": pick(persons)} if persons else None
    raise ValueError(template)


TEMPLATES = [("take-Taking", None), ("put-Placing", None), ("bring-Bringing", None),
             ("move-Cause_motion", None), ("go-Motion", None), ("find-Locating", None),
             ("open-Closure", "open.v"), ("open-Closure", "close.v"),
             ("give-Giving", None), ("turn_on-Change_operational_state", "turn on.v"),
             ("turn_on-Change_operational_state", "turn off.v"), ("fill-Filling", None),
             ("follow-Cotheme", None)]


def random_walk(rng, world, robot, steps):
    """A few random applicable actions from the world's initial state."""
    state, static, ids = world.initial_state(), world.static_facts(), world.ids
    walk = []
    for _ in range(steps):
        f = facts(state, static, ids)
        for _ in range(60):
            schema = rng.choice(robot.actions)
            args = tuple(rng.choice([e for e in ids if p.type == ANY or (p.type, e) in static]
                                    or ids) for p in schema.parameters)
            if typed(schema, args, static, ids) and applicable(schema, args, f):
                state = apply(schema, args, f, ids)
                walk.append(Action(schema.name, args))
                break
    return tuple(walk), state


def generate(seed, worlds, robots):
    """An endless, seeded stream of (problem, start state)."""
    rng = random.Random(seed)
    while True:
        wname = rng.choice(list(worlds))
        rname = rng.choice(list(robots))
        world, robot = worlds[wname], robots[rname]
        name, lu = rng.choice(TEMPLATES)
        walk, state = random_walk(rng, world, robot, rng.choice((0, 0, 1, 2, 3)))
        roles = _roles(rng, name, world, state)
        if roles is None:
            continue
        yield Problem(wname, rname, name, lu, roles, walk), state


def calibrate() -> float:
    """Milliseconds of a fixed pure-Python loop (best of 5): how fast the machine is now."""
    best = float("inf")
    for _ in range(5):
        t = time.perf_counter()
        sum(i * i for i in range(10**6))
        best = min(best, time.perf_counter() - t)
    return 1000 * best


def ms(values):
    if not values:
        return "    -      -  "
    p50 = statistics.median(values)
    p95 = statistics.quantiles(values, n=20, method="inclusive")[-1] if len(values) > 1 \
        else values[0]
    return f"{1000 * p50:6.1f} {1000 * p95:7.1f}"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--problems", type=int, default=240)
    ap.add_argument("--seed", type=int, default=5)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--fd-timeout", type=float, default=60.0)
    ap.add_argument("--no-fd", action="store_true",
                    help="skip the PDDL exports and Fast Downward (quick runs while developing)")
    ap.add_argument("--timing-only", action="store_true",
                    help="time the problems and skip every check (whole world, PDDL)")
    args = ap.parse_args(argv)

    library = load_library()
    worlds = {p.stem: load_world(p) for p in sorted(WORLDS.glob("*.json"))}
    robots = {n: load_action_model(n) for n in ("kejia", "extended")}
    rows = []
    outcomes = Counter()
    started = time.perf_counter()
    calibration = [calibrate()]
    # phase 1, timing: nothing else runs between the timed plans (whole-world grounding and
    # Fast Downward leave the process's heap and the caches in another state)
    for problem, state in generate(args.seed, worlds, robots):
        if len(rows) >= args.problems:
            break
        world, robot = worlds[problem.world], robots[problem.robot]
        meta = library.get(problem.meta).for_lu(problem.lu)
        cpu = time.process_time()
        first = plan_local(meta, problem.roles, world, robot, library=library, state=state,
                           horizon=10, timeout=10)
        cpus = [time.process_time() - cpu]
        if first.failure is not None:
            outcomes[first.failure.kind] += 1
            continue
        if not first.actions:
            outcomes["already holds"] += 1
            continue
        outcomes["kept"] += 1
        times = [first.seconds]
        for _ in range(args.repeat - 1):
            cpu = time.process_time()
            times.append(plan_local(meta, problem.roles, world, robot, library=library,
                                    state=state, horizon=10, timeout=10).seconds)
            cpus.append(time.process_time() - cpu)
        rows.append({"problem": problem, "state": state, "length": len(first.actions),
                     "clingo": statistics.median(times), "cpu": statistics.median(cpus)})
        print(f"\rtimed {len(rows)}/{args.problems} problems", end="", file=sys.stderr,
              flush=True)
    print(file=sys.stderr)
    calibration.append(calibrate())
    # phase 2, checks: the whole world with clingo, the PDDL exports with Fast Downward
    for n, row in enumerate([] if args.timing_only else rows, start=1):
        problem, state = row["problem"], row["state"]
        world, robot = worlds[problem.world], robots[problem.robot]
        meta = library.get(problem.meta).for_lu(problem.lu)
        whole = plan_local(meta, problem.roles, world, robot, library=library, state=state,
                           horizon=10, timeout=30, focused=False)
        goal = ground(meta, problem.roles, world, state)
        part = focus(goal, world, robot, state)
        row.update({"whole_same": whole.failure is None
                    and len(whole.actions) == row["length"],
                    "whole_seconds": whole.seconds, "entities": len(part.world.entities)})
        exports = {} if args.no_fd else \
            {"focus": export(part.goal, part.robot, part.world, part.state)}
        if problem.world in SMALL and not args.no_fd:
            exports["whole"] = export(goal, robot, world, state)
        for kind, task in exports.items():
            try:
                parse(task)
                row[f"{kind}_parsed"] = True
            except Exception as exc:  # the check is whether the library reads it
                row[f"{kind}_parsed"] = False
                print(f"pddl could not parse {kind} export of {problem}: {exc}",
                      file=sys.stderr)
            fd = solve(task, timeout=args.fd_timeout)
            row[f"{kind}_fd"] = fd
            replay = None
            if fd.status == "planned":
                acts = [Action(s.split()[0], tuple(s.split()[1:])) for s in fd.plan]
                sim = simulate(acts, world, robot, state)
                replay = sim.ok and achieved(goal, sim, world)
            row[f"{kind}_replays"] = replay
            row[f"{kind}_same"] = fd.status == "planned" and len(fd.plan) == row["length"]
            if not row[f"{kind}_same"]:
                print(f"{kind}: FD {fd.status} {len(fd.plan)} vs clingo {row['length']} for "
                      f"{problem} {fd.message[-300:]}", file=sys.stderr)
        print(f"\rchecked {n}/{len(rows)} problems", end="", file=sys.stderr, flush=True)
    print(file=sys.stderr)
    report(rows, outcomes, time.perf_counter() - started, args, calibration)
    return 0


def report(rows, outcomes, seconds, args, calibration):
    print(f"Local planner benchmark: {len(rows)} problems (seed {args.seed}), plans of 1-10 "
          f"actions; clingo time = median of {args.repeat} runs of plan_local")
    print(f"machine speed: calibration loop {calibration[0]:.1f} ms before the timed runs, "
          f"{calibration[1]:.1f} ms after (lower is faster)")
    print("generated and not kept: " + ", ".join(f"{k} {v}" for k, v in sorted(
        outcomes.items()) if k != "kept"))
    by_world = Counter((r["problem"].world, r["problem"].robot) for r in rows)
    print("problems by world/robot: " + ", ".join(f"{w}/{r} {n}"
                                                  for (w, r), n in sorted(by_world.items())))
    print()
    head = (f"{'actions':>8} {'n':>4} | {'clingo p50':>10} {'p95':>7} | {'CPU p50':>7} {'p95':>7}"
            f" | {'FD search p50':>13} "
            f"{'p95':>7} | {'FD wall p50':>11} {'p95':>7} | {'parsed':>6} {'FD same':>7} "
            f"{'replays':>7}")
    print("focused problems (what plan-local solves); times in ms")
    print(head)
    groups = defaultdict(list)
    for r in rows:
        for lo, hi in BUCKETS:
            if lo <= r["length"] <= hi:
                groups[f"{lo}-{hi}"].append(r)
    for key in [f"{lo}-{hi}" for lo, hi in BUCKETS] + ["all"]:
        rs = rows if key == "all" else groups.get(key, [])
        if not rs:
            continue
        fd = [r["focus_fd"] for r in rs
              if "focus_fd" in r and r["focus_fd"].status == "planned"]
        print(f"{key:>8} {len(rs):>4} | {ms([r['clingo'] for r in rs]):>18} | "
              f"{ms([r['cpu'] for r in rs]):>15} | "
              f"{ms([f.seconds for f in fd]):>21} | {ms([f.wall for f in fd]):>19} | "
              f"{pct(rs, 'focus_parsed'):>6} {pct(rs, 'focus_same'):>7} "
              f"{pct(rs, 'focus_replays'):>7}")
    small = [r for r in rows if "whole_fd" in r]
    print()
    if args.timing_only:
        return
    print(f"whole world, clingo: same plan length as with the focus on "
          f"{pct(rows, 'whole_same')} of {len(rows)} (time p50/p95 "
          f"{ms([r['whole_seconds'] for r in rows]).strip()} ms)")
    fd = [r["whole_fd"] for r in small if r["whole_fd"].status == "planned"]
    print(f"whole world exports of {', '.join(SMALL)} ({len(small)} problems): parsed "
          f"{pct(small, 'whole_parsed')}, FD same length {pct(small, 'whole_same')}, FD plan "
          f"replays {pct(small, 'whole_replays')}, FD search p50/p95 "
          f"{ms([f.seconds for f in fd]).strip()} ms")
    ents = [r["entities"] for r in rows]
    print(f"focus size: median {statistics.median(ents):g} entities (max {max(ents)}); "
          f"benchmark took {seconds:.0f} s")


def pct(rows, key):
    if not rows:
        return "-"
    return f"{100 * sum(1 for r in rows if r.get(key)) / len(rows):.1f}%"


if __name__ == "__main__":
    sys.exit(main())
