"""A container left open between two steps, rather than closed and opened again.

Each step's local plan closes again what it opened (the restore rule), so steps that reach
into the same cupboard one after another close and reopen it: "walk to the plate, find
the plate, grab the plate" opened the cupboard three times. Once every step is planned, a
close(X) whose next action on X is open(X) is dropped together with that open (and with a
walk back to X made only to close it) where the whole plan still runs in the simulator and
ends in exactly the same state. What a step asks for itself (open the fridge, go to the
cupboard, put the toys away and so close the box) is never dropped.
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
    where = [(i, k) for i, s in enumerate(steps) for k in range(len(s.actions))]
    if robot.action("close") is None or not any(
            steps[i].actions[k].name == "close" for i, k in where):
        return steps

    def action(pos: tuple[int, int]) -> Action:
        return steps[pos[0]].actions[pos[1]]

    needs: dict[int, Asked] = {}

    def free(pos: tuple[int, int]) -> bool:
        if pos[0] not in needs:
            needs[pos[0]] = asked(steps[pos[0]])
        need, act = needs[pos[0]], action(pos)
        return need is not None and not (act.args and (act.name, act.args[0]) in need)

    final: frozenset | None = None  # the whole plan's end state, once a pair is found
    dropped: set[tuple[int, int]] = set()
    backs: list[tuple[int, int]] = []
    for n, pos in enumerate(where):
        act = action(pos)
        if act.name != "close" or not act.args or not free(pos):
            continue
        thing = act.args[0]
        after = next((q for q in where[n + 1:] if q not in dropped
                      and thing in action(q).args), None)
        if after is None or after[0] == pos[0] or action(after).name != "open" \
                or not free(after):
            continue
        if final is None:
            whole = simulate([action(p) for p in where], world, robot)
            if not whole.ok:
                return steps
            final = whole.final
        if _same_end(where, action, dropped | {pos, after}, final, world, robot):
            dropped |= {pos, after}
            back = where[n - 1] if n else None
            if back is not None and back[0] == pos[0] and free(back) \
                    and action(back) == Action("moveto", (thing,)):
                backs.append(back)  # walked back to it only to close it
    # a walk back is dropped once the later closes that need the robot there are gone
    for back in backs:
        if _same_end(where, action, dropped | {back}, final, world, robot):
            dropped.add(back)
    if not dropped:
        return steps
    return [replace(s, actions=tuple(a for k, a in enumerate(s.actions)
                                     if (i, k) not in dropped))
            for i, s in enumerate(steps)]


def _same_end(where, action, dropped, final, world: World, robot: ActionModel) -> bool:
    """Whether the plan without the ``dropped`` actions still runs and ends in ``final``."""
    sim = simulate([action(p) for p in where if p not in dropped], world, robot)
    return sim.ok and sim.final == final
