"""VirtualHome as frameplan's Test 1 analogue: tasks, worlds built from their programs, goals.

Three public files (``../shared/data/knowledge``, MIT) are tied together here:

- the language-planner examples: a VirtualHome task title with natural-language steps
  ("Walk to dining room", "Grab cup"), each step one admissible action string of the
  scene (``language_planner_available_actions.json``) written out in words;
- the VirtualHome ActivityPrograms: the same tasks as scripts (``[Walk] <kitchen> (1)``);
- the embodied-agent-interface goals: for 342 programs, the object states and relations
  that hold when the program has run, in the scene graph's names (``couch``, ``novel``).

A language-planner example is turned back into a script by looking its steps up among the
admissible action strings (whose object names carry underscores), so its world and its steps
use the same names. Its gold goal is that of the program with the same title and the same
sequence of actions whose goal names only objects the example mentions.

The world of a script holds the rooms and objects its lines mention. What VirtualHome's own
scene graph would say is inferred from the script: an object is first met in the room the
agent last walked to, or inside the container open at that moment (unless the script puts
it there); objects the scene lets the agent grab, open, switch, sit on, walk to or put things in
or on get those static predicates; a thing the script closes before ever opening it was open,
and one it switches off before switching on was on.
"""

from __future__ import annotations

import hashlib
import json
import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from functools import cache
from pathlib import Path

from frameplan.knowledge.action_model import ActionModel
from frameplan.knowledge.importers.virtualhome import parse_script, render, templates
from frameplan.knowledge.logic import Literal
from frameplan.knowledge.taxonomy import Taxonomy, load_taxonomy
from frameplan.knowledge.vocabulary import ROBOT
from frameplan.planning.goal_check import GoalSpec
from frameplan.planning.plan import Action
from frameplan.planning.semantics import applicable, apply, facts, typed
from frameplan.planning.simulator import Simulation, simulate
from frameplan.planning.world import World, world_from_dict

PROGRAMS = "virtualhome_activityprograms.jsonl"
EXAMPLES = "language_planner_examples.jsonl"
AVAILABLE = "language_planner_available_actions.json"
GOALS = "eai_virtualhome_task_goals.json"

#: The rooms of VirtualHome's apartments, as scripts name them.
ROOMS = frozenset({"bathroom", "bedroom", "dining_room", "entrance_hall", "home_office",
                   "kitchen", "living_room", "livingroom"})
#: Script actions → actions of the ``virtualhome`` action model (None: not modelled).
ACTIONS: dict[str, str | None] = {
    "WALK": "walk", "RUN": "walk", "FIND": "find", "TURNTO": "turnto", "LOOKAT": "lookat",
    "WATCH": "watch", "POINTAT": "pointat", "GRAB": "grab", "PUTBACK": "put",
    "PUTIN": "putin", "PUTOBJBACK": "putobjback", "DROP": "putobjback", "TOUCH": "touch",
    "PUSH": "push", "PULL": "pull", "SQUEEZE": "squeeze", "OPEN": "open", "CLOSE": "close",
    "SWITCHON": "switchon", "SWITCHOFF": "switchoff", "TYPE": "type", "SIT": "sit",
    "LIE": "lie", "SLEEP": "sleep", "STANDUP": "standup", "WAKEUP": "standup",
    "DRINK": "drink", "READ": "read", "POUR": "pour", "WASH": "wash", "RINSE": "rinse",
    "SCRUB": "scrub", "WIPE": "wipe", "CUT": "cut", "GREET": "greet",
    "PLUGIN": "plugin", "PLUGOUT": "plugout", "PUTON": "puton", "PUTOFF": "putoff", "EAT": None,
}
#: Actions that need the agent beside the object: VirtualHome's executor walks there first.
_NEEDS_NEAR = frozenset({"find", "turnto", "lookat", "watch", "pointat", "grab", "touch",
                         "push", "pull", "open", "close", "switchon", "switchoff", "type",
                         "sit", "lie", "sleep", "read", "wash", "rinse", "scrub", "wipe", "cut",
                         "greet", "plugin", "plugout", "puton", "putoff"})
_NEEDS_FOUND = frozenset({"grab", "turnto", "lookat", "watch", "pointat", "touch", "push",
                          "pull", "type", "read", "cut", "plugin", "plugout", "puton",
                          "putoff"})
_NON_ID = re.compile(r"[^a-z0-9_]+")
_TL_OBJECT = re.compile(r"([a-z][a-z0-9_]*)\.(\d+)")


@dataclass(frozen=True)
class ScriptStep:
    """One script line: the action (upper case, as VirtualHome writes it) and entity ids."""

    action: str
    objects: tuple[str, ...]

    def __str__(self) -> str:
        return f"[{self.action}] " + " ".join(f"<{o}>" for o in self.objects)


def object_id(name: str, instance: int = 1) -> str:
    """A world id for a script object: lower case, other characters to ``_``; a second
    instance of the same name is ``name_2``."""
    ident = _NON_ID.sub("_", name.strip().lower()).strip("_") or "thing"
    if not ident[0].isalpha():
        ident = f"x_{ident}"
    return ident if instance <= 1 else f"{ident}_{instance}"


#: VirtualHome's own naming: a category prefix (``clothes_pants``, ``food_apple``), a
#: purpose (``basket_for_clothes``) or a count (``hands_both``) around the noun.
_PREFIXES = ("clothes_", "food_")


def noun_of(name: str) -> str:
    """The plain noun of a script name: ``clothes_pants`` → ``pants``, ``food_apple`` →
    ``apple``, ``basket_for_clothes`` → ``basket``, ``hands_both`` → ``hands``."""
    name = name.partition("_for_")[0].removesuffix("_both")
    for prefix in _PREFIXES:
        if name.startswith(prefix) and len(name) > len(prefix):
            return name[len(prefix):]
    return name


def base_name(entity: str) -> str:
    """The script name behind an id (``clothes_pants_2`` → ``clothes_pants``)."""
    head, _, tail = entity.rpartition("_")
    return head if head and tail.isdigit() else entity


_INSTANCE = re.compile(r"<([^<>]+)>\s*\((\d+)(?:\.\d+)?\)")


def parse_program(lines: Iterable[str]) -> tuple[ScriptStep, ...]:
    """``[PutBack] <plate> (1) <table> (1)`` lines as steps; a bad line raises ValueError."""
    steps = []
    for line in lines:
        parsed = parse_script(line)
        if parsed is None:
            raise ValueError(f"not a VirtualHome script line: {line!r}")
        instances = [object_id(n, int(i)) for n, i in _INSTANCE.findall(line)]
        steps.append(ScriptStep(parsed[0].upper(), tuple(instances)))
    return tuple(steps)


# -- the scene's affordances ---------------------------------------------------------------


@dataclass(frozen=True)
class Affordances:
    """What the scene lets the agent do with each object name, read off the admissible
    action strings ("grab cup", "put cup in fridge", "sit on couch")."""

    holdable: frozenset[str] = frozenset()
    openable: frozenset[str] = frozenset()
    switchable: frozenset[str] = frozenset()
    containers: frozenset[str] = frozenset()
    supports: frozenset[str] = frozenset()
    persons: frozenset[str] = frozenset()
    locations: frozenset[str] = frozenset()  # what the agent can walk to
    strings: frozenset[str] = frozenset()

    def types(self, name: str) -> set[str]:
        name = name.replace("-", "_")
        table = (("holdable", self.holdable), ("openable", self.openable),
                 ("switchable", self.switchable), ("container", self.containers),
                 ("support", self.supports), ("person", self.persons),
                 ("location", self.locations))
        return {t for t, names in table if name in names}


def read_affordances(path: str | Path) -> Affordances:
    strings = json.loads(Path(path).read_text(encoding="utf-8"))
    if not isinstance(strings, list) or not all(isinstance(s, str) for s in strings):
        raise ValueError(f"{path}: expected a JSON list of action strings")
    sets: dict[str, set[str]] = {k: set() for k in ("holdable", "openable", "switchable",
                                                    "containers", "supports", "persons",
                                                    "locations")}
    for text in strings:
        words = text.split()
        names = [w.replace("-", "_") for w in words]
        if words[0] == "grab" and len(words) == 2:
            sets["holdable"].add(names[1])
        elif words[0] in ("open", "close") and len(words) == 2:
            sets["openable"].add(names[1])
        elif words[:2] in (["switch", "on"], ["switch", "off"]) and len(words) == 3:
            sets["switchable"].add(names[2])
        elif words[0] in ("sit", "lie") and len(words) == 3:
            sets["supports"].add(names[2])
        elif words[:2] in (["walk", "to"], ["run", "to"]) and len(words) == 3:
            sets["locations"].add(names[2])
        elif words[0] == "greet" and len(words) == 2:
            sets["persons"].add(names[1])
        elif words[0] == "put" and len(words) == 4 and words[2] in ("in", "on"):
            sets["holdable"].add(names[1])
            sets["containers" if words[2] == "in" else "supports"].add(names[3])
    return Affordances(**{k: frozenset(v) for k, v in sets.items()},
                       strings=frozenset(strings))


# -- language-planner steps back to script lines ---------------------------------------------


@cache
def _patterns() -> tuple[tuple[re.Pattern, str], ...]:
    """Regular expressions for the English templates, most words first (``put back X``
    before ``put X on Y``), each mapping back to its script action."""
    out = []
    for action, forms in templates().items():
        for arity, template in forms.items():
            if not (action in ACTIONS or int(arity) == 0):
                continue
            regex = re.escape(template)
            for i in range(int(arity)):
                regex = regex.replace(re.escape("{" + str(i) + "}"), f"(?P<o{i}>\\S+)")
            out.append((len(template.split()), re.compile(f"^{regex}$"), action))
    out.append((3, re.compile(r"^plug out (?P<o0>\S+)$"), "PLUGOUT"))
    return tuple((p, a) for _, p, a in sorted(out, key=lambda t: -t[0]))


def invert_step(text: str, affordances: Affordances) -> ScriptStep | None:
    """The script line a language-planner step was written from, or None.

    The step is looked up among the admissible action strings with spaces read as
    underscores (``Put coffee filter on coffee maker`` ↔ ``put coffee_filter on
    coffee_maker``); a step not among them is split by its template with the longest
    object names the scene knows."""
    words = text.strip().lower().split()
    for string in _candidates(words, affordances):
        for pattern, action in _patterns():
            m = pattern.match(string)
            if m:
                objs = [m.group(f"o{i}") for i in range(len(m.groupdict()))]
                return ScriptStep(action, tuple(object_id(o) for o in objs))
    return None


def _candidates(words: list[str], affordances: Affordances) -> list[str]:
    """Ways of joining the step's words into admissible strings, known ones first."""
    n = len(words)
    out: list[str] = []
    # every split of the words into tokens joined by underscores, at most 4 objects long
    def splits(i: int) -> Iterable[list[str]]:
        if i == n:
            yield []
            return
        for j in range(i + 1, n + 1):
            for rest in splits(j):
                yield ["_".join(words[i:j]), *rest]
    for parts in splits(0) if n <= 9 else [words]:
        string = " ".join(parts)
        if string in affordances.strings:
            return [string]
        out.append(string)
    return sorted(out, key=lambda s: len(s.split()))[:64]


# -- worlds ---------------------------------------------------------------------------------


@dataclass
class _Sketch:
    order: list[str] = field(default_factory=list)
    holder: dict[str, str] = field(default_factory=dict)  # id -> the room or container
    state: dict[str, set[str]] = field(default_factory=dict)
    types: dict[str, set[str]] = field(default_factory=dict)

    def meet(self, entity: str) -> bool:
        if entity in self.types:
            return False
        self.order.append(entity)
        self.types[entity] = set()
        self.state[entity] = set()
        return True


def world_from_script(script: Sequence[ScriptStep], affordances: Affordances,
                      taxonomy: Taxonomy | None = None, name: str = "<script>") -> World:
    """The world a script runs in: its rooms and objects, placed and typed as the module
    docstring says; the agent starts in the first room the script names."""
    taxonomy = taxonomy if taxonomy is not None else _shipped_taxonomy()
    sketch = _Sketch()
    rooms = [o for s in script for o in s.objects if base_name(o) in ROOMS]
    start = rooms[0] if rooms else "home"
    put_into: dict[str, set[str]] = {}
    for s in script:
        if s.action in ("PUTBACK", "PUTIN", "POUR") and len(s.objects) == 2:
            put_into.setdefault(s.objects[1], set()).add(s.objects[0])
    closes = [(i, s.objects[0]) for i, s in enumerate(script) if s.action == "CLOSE"
              and s.objects]
    first_grab: dict[str, int] = {}
    for i, s in enumerate(script):
        if s.action == "GRAB" and s.objects:
            first_grab.setdefault(s.objects[0], i)

    def still_open(container: str, obj: str, now: int) -> bool:
        """Whether the container is open when the object is first grabbed: a thing grabbed
        after its supposed container was closed again was never inside it."""
        grab = first_grab.get(obj)
        return grab is None or not any(now < i < grab and c == container for i, c in closes)

    holdable = {o for s in script for o, t in _script_types(s) if t == "holdable"}
    holdable |= {o for s in script for o in s.objects if "holdable" in affordances.types(
        base_name(o))}
    room, open_now = start, []
    switched: dict[str, str] = {}
    opened: dict[str, str] = {}
    sketch.meet(start)
    for index, s in enumerate(script):
        for obj in s.objects:
            if base_name(obj) in ROOMS:
                sketch.meet(obj)
                continue
            if sketch.meet(obj):
                holder = next((c for c in reversed(open_now)
                               if obj in holdable and obj not in put_into.get(c, ())
                               and c != obj and still_open(c, obj, index)
                               and _can_hold(c, affordances, taxonomy)), None)
                sketch.holder[obj] = holder or room
        if s.action in ("WALK", "RUN") and s.objects and base_name(s.objects[0]) in ROOMS:
            room = s.objects[0]
        action_types = _script_types(s)
        for obj, t in action_types:
            sketch.types[obj].add(t)
        if s.action in ("PUTIN", "POUR") and len(s.objects) == 2:
            opened.setdefault(s.objects[1], "open")  # put into before any opening: open
        if s.action == "OPEN" and s.objects:
            opened.setdefault(s.objects[0], "closed")
            open_now.append(s.objects[0])
        elif s.action == "CLOSE" and s.objects:
            opened.setdefault(s.objects[0], "open")
            open_now = [c for c in open_now if c != s.objects[0]]
        elif s.action in ("SWITCHON", "SWITCHOFF") and s.objects:
            switched.setdefault(s.objects[0], "off" if s.action == "SWITCHON" else "on")
    entities = []
    for obj in sketch.order:
        base = base_name(obj)
        if base in ROOMS or obj == "home":
            entities.append({"id": obj, "class": "room"})
            continue
        types = sketch.types[obj] | affordances.types(base)
        entity: dict = {"id": obj, "class": _class_noun(base, taxonomy, types)}
        holder = sketch.holder.get(obj, start)
        entity["in"] = holder
        if base_name(holder) not in ROOMS and holder != "home":
            sketch.types[holder] |= {"container", "openable"}
        state = []
        if obj in opened and (opened[obj] == "closed" or "openable" in types):
            state.append(opened[obj])
            types.add("openable")
        if obj in switched:
            state.append(switched[obj])
            types.add("switchable")
        entity["types"] = sorted(types)
        if state:
            entity["state"] = state
        entities.append(entity)
    # holders met later may have gained types (a container something was inside)
    for entity in entities:
        if "types" in entity:
            extra = sketch.types[entity["id"]]
            entity["types"] = sorted(set(entity["types"]) | {t for t in extra
                                                              if t in ("container",
                                                                       "openable")})
    return world_from_dict({"robot": {"at": start}, "entities": entities}, name, taxonomy)


@cache
def _shipped_taxonomy() -> Taxonomy:
    """Loaded once: building a thousand worlds should not read the taxonomy a thousand times."""
    return load_taxonomy()


def _can_hold(entity: str, affordances: Affordances, taxonomy: Taxonomy) -> bool:
    """Whether things can be inside ``entity`` (a fridge, a dishwasher; not a window)."""
    name = base_name(entity)
    return bool(affordances.types(name) & {"container", "support"}) or taxonomy.is_a(
        _class_noun(name, taxonomy, affordances.types(name)), "Containable_Obj")


def _script_types(step: ScriptStep) -> list[tuple[str, str]]:
    """Static predicates a script line shows its objects have (one grabs only holdable
    things, puts things only in containers or on supports ...)."""
    o = step.objects
    table = {"GRAB": [(0, "holdable")], "OPEN": [(0, "openable")], "CLOSE": [(0, "openable")],
             "SWITCHON": [(0, "switchable")], "SWITCHOFF": [(0, "switchable")],
             "PUTBACK": [(0, "holdable"), (1, "support")],
             "PUTIN": [(0, "holdable"), (1, "container")], "POUR": [(0, "holdable")],
             "DRINK": [(0, "holdable")], "PUTOBJBACK": [(0, "holdable")],
             "DROP": [(0, "holdable")], "GREET": [(0, "person")], "SQUEEZE": [(0, "holdable")]}
    return [(o[i], t) for i, t in table.get(step.action, []) if i < len(o)]


def _class_noun(name: str, taxonomy: Taxonomy, types: Iterable[str] = ()) -> str:
    """The plain noun of the script name (``noun_of``) if the taxonomy knows it, else the
    name, else its last word; a
    sense that makes a thing a room or a person the scene does not (WordNet's toilet is a
    room, its face a person) gives way to the neutral noun ``object``."""
    for candidate in dict.fromkeys((noun_of(name), name, noun_of(name).split("_")[-1])):
        if taxonomy.sense(candidate).synset is None:
            continue
        classes = taxonomy.classes_of(candidate)
        if ("Room" in classes and name not in ROOMS) or (
                "Person" in classes and "person" not in types):
            return "object"
        return candidate
    return name


# -- replaying a script ----------------------------------------------------------------------


def replay_script(script: Sequence[ScriptStep], world: World, robot: ActionModel
                  ) -> tuple[tuple[Action, ...], Simulation]:
    """Run a script with the ``virtualhome`` action model, doing what VirtualHome's executor
    does implicitly: it walks to an object before acting on it, and looks for it before
    handling it. A walk to where the agent already is, is dropped; unmodelled lines
    (eating) are left out. The actions are then replayed by the
    simulator, which reports the first one that cannot run."""
    static, ids = world.static_facts(), world.ids
    state = world.initial_state()
    actions: list[Action] = []

    def run(action: Action) -> bool:
        nonlocal state
        schema = robot.action(action.name)
        if schema is None or not typed(schema, action.args, static, ids):
            return False
        f = facts(state, static, ids)
        if not applicable(schema, action.args, f):
            # what VirtualHome tolerates: an action whose outcome already holds changes
            # nothing (switching on what is on, grabbing what is in hand)
            binding = schema.binding(action.args)
            plain = [e.literal.ground(binding) for e in schema.effects if not e.variables
                     and not e.condition]
            return bool(plain) and all(f.holds(lit) for lit in plain)
        state = apply(schema, action.args, f, ids)
        actions.append(action)
        return True

    for s in script:
        name = ACTIONS.get(s.action)
        if name is None or any(o not in ids for o in s.objects):
            continue
        now = facts(state, static, ids)
        if name == "walk":
            if s.objects and not now.holds(Literal("near", (ROBOT, s.objects[0]))):
                run(Action("walk", s.objects[:1]))
            continue
        objects = s.objects
        if name == "sleep" and not objects:  # [Sleep] names no object: what one lies on
            objects = tuple(a[2] for a in state if a[:2] == ("on", ROBOT))[:1]
            if not objects:
                continue
        target = objects[-1] if name in ("put", "putin", "pour") else (
            objects[0] if objects else None)
        if target is not None and name in _NEEDS_NEAR | {"put", "putin", "pour"} \
                and not now.holds(Literal("near", (ROBOT, target))):
            run(Action("walk", (target,)))
        if target is not None and name in _NEEDS_FOUND \
                and not facts(state, static, ids).holds(Literal("found", (ROBOT, target))):
            run(Action("find", (target,)))
        if not run(Action(name, objects)):
            actions.append(Action(name, objects))  # kept, so the simulator says why
            break
    return tuple(actions), simulate(actions, world, robot)


# -- gold goals ------------------------------------------------------------------------------


@dataclass(frozen=True)
class GoldGoal:
    """One program's gold goal in the scene graph's terms (ids are graph node ids)."""

    program: str  # "27_2" for file27_2.txt
    title: str
    states: tuple[tuple[int, str], ...]  # (node, ON | CLOSED | SITTING ...)
    relations: tuple[tuple[int, str, int], ...]  # (from, ON | INSIDE | HOLDS_RH ..., to)
    actions: tuple[tuple[str, ...], ...]  # ("LOOKAT", "WATCH"): one of them must happen
    classes: tuple[tuple[int, str], ...]  # node → class name
    text: str = ""

    def class_of(self, node: int) -> str | None:
        return dict(self.classes).get(node)


def read_gold_goals(path: str | Path) -> dict[str, GoldGoal]:
    """Every program's goal (``{scene: {title: {program: {vh_goal, tl_goal}}}}``); programs
    with an empty goal are left out."""
    data = json.loads(Path(path).read_text(encoding="utf-8"))
    out: dict[str, GoldGoal] = {}
    for scene in data.values():
        for title, programs in scene.items():
            for program, entry in programs.items():
                vh = entry.get("vh_goal") or {}
                goal = vh.get("goal") or []
                if not goal and not vh.get("actions"):
                    continue
                text = entry.get("tl_goal") or ""
                classes = {int(n): c for c, n in _TL_OBJECT.findall(text)}
                classes.update({g["id"]: g["class_name"] for g in goal if "state" in g})
                out[program] = GoldGoal(
                    program, title,
                    tuple((g["id"], g["state"]) for g in goal if "state" in g),
                    tuple((g["from_id"], g["relation_type"], g["to_id"])
                          for g in goal if "relation_type" in g),
                    tuple(tuple(a.split("|")) for a in vh.get("actions") or []),
                    tuple(sorted(classes.items())), text)
    return out


_STATE_LITERALS = {"ON": "switched_on", "OFF": "switched_off", "OPEN": "opened",
                   "CLOSED": "closed", "CLEAN": "clean", "DIRTY": "dirty"}


def goal_spec(goal: GoldGoal, world: World) -> GoalSpec:
    """The gold goal over ``world``'s entities: the k-th graph node of a class is the k-th
    world entity of that name. The agent's states map as the virtualhome action model says
    (sitting or lying on X: on(robot, X); holding: grasping; close to: near; facing: found);
    plugged-in and worn things are not modelled."""
    entities: dict[str, list[str]] = {}
    for e in world.entities:
        entities.setdefault(base_name(e.id), []).append(e.id)
    nodes: dict[int, str | None] = {}
    by_class: dict[str, list[int]] = {}
    for node, cls in goal.classes:
        by_class.setdefault(cls, []).append(node)
    for cls, ids in by_class.items():
        if cls == "character":
            nodes.update({n: ROBOT for n in ids})
            continue
        have = entities.get(object_id(cls), [])
        for k, n in enumerate(sorted(ids)):
            nodes[n] = have[k] if k < len(have) else None
    clauses, unmodelled, unresolved = [], [], []

    def name(node: int) -> str:
        return f"{goal.class_of(node)}.{node}"

    for node, state in goal.states:
        who = nodes.get(node)
        text = f"{state}({name(node)})"
        if who is None:
            unresolved.append(text)
        elif state in ("SITTING", "LYING") and who == ROBOT:
            clauses.append(tuple(Literal("on", (ROBOT, e)) for e in world.ids))
        elif state in _STATE_LITERALS and who != ROBOT:
            clauses.append((Literal(_STATE_LITERALS[state], (who,)),))
        else:
            unmodelled.append(text)
    for a, rel, b in goal.relations:
        x, y = nodes.get(a), nodes.get(b)
        text = f"{rel}({name(a)}, {name(b)})"
        if x is None or y is None:
            unresolved.append(text)
            continue
        clause = _relation(rel, x, y)
        if clause is None:
            unmodelled.append(text)
        else:
            clauses.append(clause)
    actions = tuple(frozenset(n for n in (ACTIONS.get(a) for a in alts) if n)
                    for alts in goal.actions)
    return GoalSpec(tuple(clauses), tuple(a for a in actions if a), tuple(unmodelled),
                    tuple(unresolved))


def _relation(rel: str, x: str, y: str) -> tuple[Literal, ...] | None:
    if x == ROBOT:
        return {"ON": (Literal("on", (ROBOT, y)),), "HOLDS_RH": (Literal("grasping", (x, y)),),
                "HOLDS_LH": (Literal("grasping", (x, y)),), "CLOSE": (Literal("near", (x, y)),),
                "FACING": (Literal("found", (x, y)),),
                "INSIDE": (Literal("near", (x, y)),)}.get(rel)
    if y == ROBOT:
        return None  # worn by the agent (a headset on the character)
    if rel == "ON":
        return (Literal("on", (x, y)), Literal("in", (x, y)))
    if rel == "INSIDE":
        return (Literal("in", (x, y)),)
    return None


# -- the task set ----------------------------------------------------------------------------


@dataclass(frozen=True)
class VirtualHomeTask:
    """A language-planner example: the task, its steps, its script and its program."""

    key: str  # a stable id: "lp-" + the first 10 hex digits of a hash of title and steps
    title: str
    steps: tuple[str, ...]
    script: tuple[ScriptStep, ...]
    program: str | None = None  # the linked program's id, e.g. "27_2", when it has a goal
    unreadable: tuple[str, ...] = ()  # steps that are no admissible action string

    @property
    def split(self) -> str:
        return split_of(self.title)


def split_of(title: str) -> str:
    """dev or test, by task title, so that no title is in both: the title's SHA-1 modulo 5
    is 0 for dev (about a fifth of the titles)."""
    digest = hashlib.sha1(title.strip().lower().encode("utf-8")).digest()
    return "dev" if digest[0] % 5 == 0 else "test"


def read_tasks(directory: str | Path) -> list[VirtualHomeTask]:
    """The distinct language-planner examples of ``directory``, each with its script and,
    when one matches, the id of the program whose gold goal it is checked against."""
    root = Path(directory)
    affordances = read_affordances(root / AVAILABLE)
    goals = read_gold_goals(root / GOALS) if (root / GOALS).is_file() else {}
    programs = _goal_programs(root / PROGRAMS, goals) if goals else {}
    seen: dict[tuple[str, tuple[str, ...]], None] = {}
    with (root / EXAMPLES).open(encoding="utf-8") as fh:
        for line in fh:
            if line.strip():
                obj = json.loads(line)
                seen.setdefault((obj["task"].strip(), tuple(s.strip() for s in obj["steps"])))
    tasks = []
    for title, steps in seen:
        script, bad = [], []
        for text in steps:
            step = invert_step(text, affordances)
            if step is None:
                bad.append(text)
            else:
                script.append(step)
        key = "lp-" + hashlib.sha1("\n".join((title, *steps)).encode("utf-8")).hexdigest()[:10]
        program = _link(title, script, programs, goals)
        tasks.append(VirtualHomeTask(key, title, steps, tuple(script), program, tuple(bad)))
    return tasks


def _goal_programs(path: Path, goals: dict[str, GoldGoal]) -> dict[tuple, list[str]]:
    """(title, action sequence) → ids of the programs with a gold goal."""
    out: dict[tuple, list[str]] = {}
    with path.open(encoding="utf-8") as fh:
        for line in fh:
            obj = json.loads(line)
            m = re.search(r"file(\d+_\d+)\.txt$", obj.get("id", ""))
            if not (m and m.group(1) in goals and obj["id"].startswith("results_intentions")):
                continue
            verbs = tuple(render(*parse_script(s)).split()[0] for s in obj["steps"])
            out.setdefault((obj["title"].strip().lower(), verbs), []).append(m.group(1))
    return out


def _link(title: str, script: Sequence[ScriptStep], programs: dict[tuple, list[str]],
          goals: dict[str, GoldGoal]) -> str | None:
    verbs = tuple(render(s.action, [base_name(o) for o in s.objects]).split()[0]
                  for s in script)
    names = {base_name(o) for s in script for o in s.objects}
    for program in programs.get((title.lower(), verbs), []):
        wanted = {object_id(c) for _, c in goals[program].classes} - {"character"}
        if wanted <= names:
            return program
    return None

