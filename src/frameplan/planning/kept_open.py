"""A container left open between two steps, rather than closed and opened again.

Each step's local plan closes again what it opened (the restore rule), so steps that reach
into the same cupboard one after another close and reopen it: "walk to the plate, find
the plate, grab the plate" opened the cupboard three times. Once every step is planned, a
close(X) whose next action on X is open(X) is dropped together with that open (and with a
walk back to X made only to close it) where the whole plan still runs in the simulator and
ends in exactly the same state. What a step asks for itself (open the fridge, go to the
cupboard, put the toys away and so close the box) is never dropped.

The same holds within one step that does a thing in turn for each of several ("put all
the toys in the toy box": each toy's plan closes the box the next one opens): there only
the step's last close is asked for, and it stays, being followed by no open.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import replace

from frameplan.knowledge.action_model import ActionModel
from frameplan.planning.global_plan import StepResult
from frameplan.planning.plan import Action
from frameplan.planning.simulator import simulate
from frameplan.planning.world import World

#: (action name, entity) pairs a step's own meaning needs; None: all of its actions.
Asked = frozenset[tuple[str, str]] | None


def keep_open(steps: Sequence[StepResult], world: World, robot: ActionModel,
              asked: Callable[[StepResult], Asked]) -> list[StepResult]:
    """The steps with each such close and reopen dropped (the steps unchanged when none
    is)."""
    steps = list(steps)
    runs = left_open([s.actions for s in steps], world, robot, lambda i: asked(steps[i]))
    if all(r is s.actions for r, s in zip(runs, steps, strict=True)):
        return steps
    return [replace(s, actions=r) for s, r in zip(steps, runs, strict=True)]


def left_open(runs: Sequence[tuple[Action, ...]], world: World, robot: ActionModel,
              asked: Callable[[int], Asked], state: frozenset | None = None, *,
              away: bool = False, end: frozenset | None = None
              ) -> list[tuple[Action, ...]]:
    """The runs of actions (one a step, or one a thing a step does in turn) done from
    ``state`` (default: the world's start), each close of a thing whose next action, in a
    later run, is opening it dropped with that open, where the whole still runs and ends
    the same; ``asked(i)``: what run i asks for itself. With ``away``, actions on the thing
    that leave it as it is (going to it, finding it) may come between: the robot walks off
    and back with it open. ``end``: the state they must end in (default: where the
    simulator takes them). The runs are returned as they are when nothing is dropped."""
    runs = list(runs)
    where = [(i, k) for i, r in enumerate(runs) for k in range(len(r))]
    if robot.action("close") is None or not any(
            runs[i][k].name == "close" for i, k in where):
        return runs

    def action(pos: tuple[int, int]) -> Action:
        return runs[pos[0]][pos[1]]

    needs: dict[int, Asked] = {}

    def free(pos: tuple[int, int]) -> bool:
        if pos[0] not in needs:
            needs[pos[0]] = asked(pos[0])
        need, act = needs[pos[0]], action(pos)
        return need is not None and not (act.args and (act.name, act.args[0]) in need)

    final = end  # the whole's end state (simulated once a pair is found, if not given)
    dropped: set[tuple[int, int]] = set()
    backs: list[tuple[int, int]] = []
    for n, pos in enumerate(where):
        act = action(pos)
        if act.name != "close" or not act.args or not free(pos):
            continue
        thing = act.args[0]
        after = next((q for q in where[n + 1:] if q not in dropped
                      and thing in action(q).args
                      and not (away and _leaves_open(robot, action(q).name))), None)
        if after is None or after[0] == pos[0] or action(after).name != "open" \
                or not free(after):
            continue
        if final is None:
            whole = simulate([action(p) for p in where], world, robot, state)
            if not whole.ok:
                return runs
            final = whole.final
        if _same_end(where, action, dropped | {pos, after}, final, world, robot, state):
            dropped |= {pos, after}
            back = where[n - 1] if n else None
            if back is not None and back[0] == pos[0] and free(back) \
                    and action(back) == Action("moveto", (thing,)):
                backs.append(back)  # walked back to it only to close it
    # a walk back is dropped once the later closes that need the robot there are gone
    for back in backs:
        if _same_end(where, action, dropped | {back}, final, world, robot, state):
            dropped.add(back)
    if not dropped:
        return runs
    return [tuple(a for k, a in enumerate(r) if (i, k) not in dropped) if
            any((i, k) in dropped for k in range(len(r))) else r
            for i, r in enumerate(runs)]


def _leaves_open(robot: ActionModel, name: str) -> bool:
    """Whether the robot's action never opens or closes anything."""
    schema = robot.action(name)
    return schema is not None and not any(
        e.literal.predicate in ("opened", "closed") for e in schema.effects)


def _same_end(where, action, dropped, final, world: World, robot: ActionModel,
              state: frozenset | None = None) -> bool:
    """Whether the plan without the ``dropped`` actions still runs and ends in ``final``."""
    sim = simulate([action(p) for p in where if p not in dropped], world, robot, state)
    return sim.ok and sim.final == final
