"""VirtualHome ActivityPrograms (JSONL: ``title``, ``description``, ``steps`` in script form).

A script step such as ``[PutBack] <plate> (1) <table> (1)`` is stored as written and
rendered into an English step ("put plate on table") from the templates in
``knowledge/data/virtualhome_actions.json``, so that the NLP reads it like any other step.
An object is said by its name without the source's category prefix ("clothes_shirt" is a
shirt: "walk to clothes shirt" read "clothes" as the goal and "shirt" as nothing).
"""

from __future__ import annotations

import json
import re
from collections.abc import Iterator
from functools import cache
from importlib import resources
from pathlib import Path

from frameplan.knowledge.importers._lines import (
    fail,
    json_lines,
    required_str,
    required_str_list,
)
from frameplan.knowledge.records import Record, StepRecord, TaskRecord

_SCRIPT = re.compile(
    r"^\[(?P<action>[A-Za-z]+)\](?P<args>(?:\s*<[^<>]+>\s*\(\d+(?:\.\d+)?\))*)\s*$")
_ARG = re.compile(r"<([^<>]+)>\s*\(\d+(?:\.\d+)?\)")


@cache
def _spec() -> dict:
    text = resources.files("frameplan.knowledge.data").joinpath(
        "virtualhome_actions.json").read_text("utf-8")
    return json.loads(text)


def templates() -> dict[str, dict[str, str]]:
    return _spec()["actions"]


@cache
def revision() -> str:
    """What, beside a file's bytes, decides the steps read from it: the templates and
    object names (a store re-imports the file when they change)."""
    return json.dumps(_spec(), sort_keys=True)


def object_name(raw: str) -> str:
    """How a script's object is said: "clothes_shirt" → "shirt", "hands_both" → "hands",
    "food_food" → "food"."""
    spec = _spec().get("objects", {})
    parts = spec.get("renamed", {}).get(raw, raw).split("_")
    if len(parts) > 1 and parts[0] in spec.get("drop_prefixes", ()):
        parts = parts[1:]
    if len(parts) > 1 and parts[-1] in spec.get("drop_suffixes", ()):
        parts = parts[:-1]
    return " ".join(p for p in parts if p)


def render(action: str, objects: list[str]) -> str:
    """English for one script step: the action's template for this many objects."""
    names = [object_name(o.strip()) for o in objects]
    template = templates().get(action.upper(), {}).get(str(len(names)))
    if template is None:
        return " ".join([action.lower(), *names])
    return template.format(*names)


def parse_script(step: str) -> tuple[str, list[str]] | None:
    match = _SCRIPT.match(step.strip())
    if match is None:
        return None
    return match["action"], _ARG.findall(match["args"])


def read_virtualhome(path: Path) -> Iterator[Record]:
    for number, obj in json_lines(path):
        title = required_str(path, number, obj, "title")
        steps = []
        for i, raw in enumerate(required_str_list(path, number, obj, "steps")):
            parsed = parse_script(raw)
            if parsed is None:
                fail(path, number, f"step {i + 1} is not a VirtualHome script step: {raw!r}")
            steps.append(StepRecord(render(*parsed), script=raw))
        description = obj.get("description") or ""
        ext_id = obj.get("id")
        yield TaskRecord(title, tuple(steps), number, description=str(description).strip(),
                         ext_id=str(ext_id) if ext_id is not None else None)
