"""Audit the curated knowledge base (``knowledge/data/kb/*_tasks.tsv``, ``*_help.tsv``).

The files are read with the OMICS importer (so a malformed line fails as an import would)
and every task's steps are parsed as one flow by the SemanticParser, the way the global
planner reads them, pronouns and omitted roles included. The report counts tasks,
desires and duplicates, and sorts steps into: no frame at all; a frame without a
Re-FrameNet definition; a frame marked unsupported; a frame with a definition; and steps
that name another task of the KB (the hierarchy). Run::

    .venv/bin/python tools/check_kb.py [--files F ...] [--show N] [--json OUT]

Exit status 1 when a file does not load or when there are duplicates.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections import Counter
from itertools import pairwise
from pathlib import Path

from frameplan.errors import FrameplanError
from frameplan.knowledge.importers.omics import read_omics
from frameplan.knowledge.records import TaskRecord
from frameplan.knowledge.text import normalize

KB_DIR = Path(__file__).resolve().parents[1] / "src" / "frameplan" / "knowledge" / "data" / "kb"


def kb_files(directory: Path = KB_DIR) -> tuple[list[Path], list[Path]]:
    """The curated task and help tables, in name order."""
    return sorted(directory.glob("*_tasks.tsv")), sorted(directory.glob("*_help.tsv"))


def load(tasks_files: list[Path], help_files: list[Path]):
    tasks = [r for f in tasks_files for r in read_omics(f, table="tasks")]
    helps = [r for f in help_files for r in read_omics(f, table="help")]
    return tasks, helps


def duplicates(tasks_files: list[Path], help_files: list[Path]) -> dict[str, list]:
    """Within each file: a task row given twice (same title and steps, after
    normalisation), a help pair given twice, a step repeated right after itself, and tasks
    that list themselves as a step. A title with several decompositions is no duplicate
    (OMICS has many per task); the report counts them."""
    out: dict[str, list] = {"task_rows": [], "help_pairs": [], "adjacent_repeated_steps": [],
                            "task_is_its_own_step": []}
    for path in tasks_files:
        part = _duplicates(list(read_omics(path, table="tasks")), [])
        for key, values in part.items():
            out[key] += [f"{path.name}: {v}" for v in values]
    for path in help_files:
        part = _duplicates([], list(read_omics(path, table="help")))
        out["help_pairs"] += [f"{path.name}: {v}" for v in part["help_pairs"]]
    return out


def _duplicates(tasks, helps) -> dict[str, list]:
    rows = Counter((normalize(t.title), tuple(normalize(x.text) for x in t.steps))
                   for t in tasks)
    pairs = Counter((normalize(h.desire), normalize(h.task)) for h in helps)
    repeated_steps = [t.title for t in tasks if _adjacent_repeat(t)]
    own_step = [t.title for t in tasks
                if normalize(t.title) in {normalize(s.text) for s in t.steps}]
    return {"task_rows": sorted(k[0] for k, n in rows.items() if n > 1),
            "help_pairs": sorted(" -> ".join(k) for k, n in pairs.items() if n > 1),
            "adjacent_repeated_steps": repeated_steps, "task_is_its_own_step": own_step}


def _adjacent_repeat(task: TaskRecord) -> bool:
    texts = [normalize(s.text) for s in task.steps]
    return any(a == b for a, b in pairwise(texts))


def audit(tasks, helps, parser, library) -> dict:
    titles = {normalize(t.title) for t in tasks}
    kinds: Counter[str] = Counter()
    no_frame: list[str] = []
    no_rfn: Counter[str] = Counter()
    no_rfn_examples: dict[str, str] = {}
    unsupported: Counter[str] = Counter()
    frames: Counter[str] = Counter()
    pronouns = recovered = 0
    task_steps: Counter[str] = Counter()
    for task in tasks:
        texts = [s.text for s in task.steps]
        parsed = parser.parse_flow(texts)
        by_item: dict[int, list] = {}
        for f in parsed.frames:
            by_item.setdefault(f.item or 0, []).append(f)
        for i, text in enumerate(texts):
            if normalize(text) in titles:
                kinds["names_a_task"] += 1
                task_steps[normalize(text)] += 1
                continue
            found = by_item.get(i, [])
            if not found:
                kinds["no_frame"] += 1
                no_frame.append(text)
                continue
            main = found[0]
            frames[main.frame] += 1
            pronouns += sum(1 for e in main.elements if e.rule == "pronoun")
            recovered += sum(1 for e in main.elements if e.rule == "recovered")
            if main.frame not in library.by_frame:
                kinds["frame_without_rfn"] += 1
                no_rfn[main.frame] += 1
                no_rfn_examples.setdefault(main.frame, text)
            elif library.for_frame(main.frame).unsupported:
                kinds["unsupported_frame"] += 1
                unsupported[main.frame] += 1
            else:
                kinds["frame_with_rfn"] += 1
    help_tasks = Counter("names_a_task" if normalize(h.task) in titles else "free_text"
                         for h in helps)
    steps = sum(len(t.steps) for t in tasks)
    return {
        "tasks": len(tasks), "distinct_tasks": len(titles), "steps": steps,
        "help_entries": len(helps), "distinct_desires": len({normalize(h.desire) for h in helps}),
        "help_tasks": dict(help_tasks),
        "steps_by_kind": dict(kinds), "pronoun_roles": pronouns, "recovered_roles": recovered,
        "frames": dict(frames.most_common()),
        "frames_without_rfn": {f: {"steps": n, "example": no_rfn_examples[f]}
                               for f, n in no_rfn.most_common()},
        "unsupported_frames": dict(unsupported.most_common()),
        "steps_without_frame": no_frame,
        "tasks_used_as_steps": len(task_steps),
    }


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--files", nargs="*", type=Path,
                   help="KB files (default: every *_tasks.tsv and *_help.tsv of the KB dir)")
    p.add_argument("--show", type=int, default=15, help="examples to list per problem")
    p.add_argument("--json", type=Path, help="write the full report here")
    args = p.parse_args(argv)
    if args.files:
        tasks_files = [f for f in args.files if f.name.endswith("_tasks.tsv")]
        help_files = [f for f in args.files if f.name.endswith("_help.tsv")]
    else:
        tasks_files, help_files = kb_files()
    try:
        tasks, helps = load(tasks_files, help_files)
    except FrameplanError as exc:
        print(f"check_kb: {exc}", file=sys.stderr)
        return 1
    dupes = duplicates(tasks_files, help_files)

    from frameplan import api

    parser = api.load_semantic_parser()
    library = api.load_library()
    report = {"files": [str(f) for f in tasks_files + help_files],
              **audit(tasks, helps, parser, library), "duplicates": dupes}
    report["titles_with_several_decompositions"] = sorted(
        k for k, n in Counter(normalize(t.title) for t in tasks).items() if n > 1)
    steps = report["steps"]
    kinds = report["steps_by_kind"]
    print(f"tasks: {report['tasks']} rows, {report['distinct_tasks']} distinct; "
          f"steps: {steps}")
    print(f"help: {report['help_entries']} entries, {report['distinct_desires']} distinct "
          f"desires; help tasks naming a KB task: {report['help_tasks'].get('names_a_task', 0)}")
    for kind in ("frame_with_rfn", "names_a_task", "unsupported_frame", "frame_without_rfn",
                 "no_frame"):
        n = kinds.get(kind, 0)
        print(f"  {kind:18} {n:5}  {100 * n / max(1, steps):5.1f} %")
    print(f"  pronoun roles resolved: {report['pronoun_roles']}; roles recovered: "
          f"{report['recovered_roles']}; tasks used as steps: {report['tasks_used_as_steps']}")
    for frame, info in list(report["frames_without_rfn"].items())[:args.show]:
        print(f"  no RFN  {frame:28} {info['steps']:3}  e.g. {info['example']!r}")
    for text in report["steps_without_frame"][:args.show]:
        print(f"  no frame  {text!r}")
    for frame, n in list(report["unsupported_frames"].items())[:args.show]:
        print(f"  unsupported  {frame:24} {n:3}")
    several = report["titles_with_several_decompositions"]
    print(f"  titles with several decompositions (across files): {len(several)}"
          + (f" ({', '.join(several[:args.show])})" if several else ""))
    bad = sum(len(v) for v in dupes.values())
    for key, values in dupes.items():
        for v in values:
            print(f"  duplicate {key}: {v}")
    print(f"duplicates: {bad}")
    if args.json:
        args.json.write_text(json.dumps(report, indent=1) + "\n", encoding="utf-8")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
