"""Markdown for results: sections of docs/results.md, replaced in place between markers."""

from __future__ import annotations

import os
import platform
from pathlib import Path


def machine() -> str:
    return (f"{platform.machine()}, {os.cpu_count()} cores, Python "
            f"{platform.python_version()}, {platform.system()} {platform.release()}")


def save_figure(fig, path: str | os.PathLike[str]) -> Path:
    """Write a matplotlib figure as PNG (making its folder) and free it."""
    import matplotlib.pyplot as plt

    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path)
    plt.close(fig)
    return path


def check_names(names, known, what: str) -> None:
    """ValueError naming the first of ``names`` not in ``known`` ("unknown round 'X'")."""
    for name in names:
        if name not in known:
            raise ValueError(f"unknown {what} {name!r}; {what}s are {', '.join(known)}")


def split_parts(results: dict, split: str):
    """(set name, that set's results in ``split``, its rounds, items per round) for each set
    of an evaluation that has the split."""
    for name, splits in results["sets"].items():
        part = splits.get(split)
        if part is not None:
            rounds = part["rounds"]
            yield name, part, rounds, next(iter(rounds.values()))["n"]


def rounds_table(title: str, rounds: dict, rows: list[tuple[str, str]]) -> list[str]:
    """Markdown lines of a table with a column per round: ``rows`` are (label, key of the
    round's counts); a last row gives each round's percent."""
    return ["| " + title + " | " + " | ".join(rounds) + " |",
            "| --- | " + " | ".join("---" for _ in rounds) + " |",
            *("| " + label + " | " + " | ".join(str(r[key]) for r in rounds.values()) + " |"
              for label, key in rows),
            "| Percent (%) | " + " | ".join(f"{r['percent']:.2f}" for r in rounds.values())
            + " |"]


def replace_section(path: str | os.PathLike[str], name: str, body: str) -> Path:
    """Write ``body`` between ``<!-- name:begin -->`` and ``<!-- name:end -->`` in ``path``."""
    path = Path(path)
    begin, end = f"<!-- {name}:begin -->", f"<!-- {name}:end -->"
    text = path.read_text(encoding="utf-8") if path.exists() else "# Results\n"
    block = f"{begin}\n{body.rstrip()}\n{end}"
    if begin in text and end in text:
        head, rest = text.split(begin, 1)
        text = head + block + rest.split(end, 1)[1]
    else:
        text = text.rstrip() + "\n\n" + block + "\n"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text, encoding="utf-8")
    return path


def _row(name: str, t: dict) -> str:
    return (f"| {name} | {t['accuracy']:.2f} | {t['correct']:,} / {t['n']:,} | "
            f"{t['gold_in_candidates']:.2f} |")


def frames_markdown(results: dict) -> str:
    """The frame-identification section for one split's results."""
    fn = results["framenet"]
    split = results["split"]
    lines = [f"### FrameNet 1.7 {split}, gold targets",
             "", "| targets | accuracy % | correct / n | gold frame among candidates % |",
             "| --- | --- | --- | --- |"]
    for key, name in (("verbs", "verbs"), ("ambiguous_verbs", "verbs with ≥ 2 candidate frames"),
                      ("all", "all parts of speech"),
                      ("ambiguous_all", "all with ≥ 2 candidate frames")):
        lines.append(_row(name, fn[key]))
    lines += ["", "Most frequent errors (gold → predicted): " + "; ".join(
        f"{e['gold']} → {e['predicted']} ({e['count']})" for e in fn["top_errors"][:10]) + "."]
    if "in_domain_dev" in results:
        d = results["in_domain_dev"]
        ti = d["target_identification"]
        lines += ["", "### In-domain dev (frameplan's corpus, never trained on)", "",
                  "| measure | value |", "| --- | --- |",
                  f"| frames, gold targets and gold LU | "
                  f"{d['frames_gold_targets_gold_lu']['all']['accuracy']:.2f} % "
                  f"({d['frames_gold_targets_gold_lu']['all']['correct']} / "
                  f"{d['frames_gold_targets_gold_lu']['all']['n']}) |",
                  f"| frames, gold targets, LU from target identification | "
                  f"{d['frames_gold_targets_predicted_lu']['all']['accuracy']:.2f} % |",
                  f"| target identification P / R / F1 | {ti['precision']:.2f} / "
                  f"{ti['recall']:.2f} / {ti['f1']:.2f} |"]
    return "\n".join(lines)
