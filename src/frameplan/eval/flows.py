"""Recovery and pronoun resolution on frameplan's annotated instruction flows.

Each record is a flow of steps (``"flow": [...]``) or one multi-clause command (``"text"``),
with gold frames; a recoverable role is gold-``recovered`` (with the entity it comes from)
or gold-``unspecified``, and a pronoun element has its antecedent in ``refers``. Frames and
targets are given (gold), so the scores measure recovery, not frame identification.
A recovered role is right when it has the gold name and the gold entity's head word; an
unspecified one when nothing fills it; a pronoun when its antecedent has the gold head.
"""

from __future__ import annotations

import json
import os
from collections.abc import Iterator
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

from frameplan.errors import Errors, ImportFormatError
from frameplan.knowledge.annotations import locate_text
from frameplan.nlp.dependencies import head_token
from frameplan.nlp.smr import SemanticParser
from frameplan.types import FramePrediction


def flows_dir() -> Path:
    return Path(str(resources.files("frameplan.corpora").joinpath("flows", "src")))


def read_flows(directory: str | os.PathLike[str] | None = None,
               split: str | None = None) -> Iterator[dict]:
    for path in sorted(Path(directory or flows_dir()).glob("*.jsonl")):
        with path.open(encoding="utf-8") as fh:
            for number, line in enumerate(fh, 1):
                if not line.strip():
                    continue
                try:
                    record = json.loads(line)
                except ValueError as exc:
                    raise ImportFormatError(Errors.E302.format(path=path, line=number,
                                                               reason=exc),
                                            path=str(path), line=number) from None
                if split is None or record.get("split") == split:
                    yield record


@dataclass
class Tally:
    right: int = 0
    total: int = 0

    def add(self, ok: bool) -> None:
        self.right += ok
        self.total += 1

    def as_dict(self) -> dict:
        return {"accuracy": round(100 * self.right / self.total, 2) if self.total else None,
                "right": self.right, "n": self.total}


def evaluate_flows(parser: SemanticParser, records) -> dict:
    recovered, unspecified, pronouns, kinds = Tally(), Tally(), Tally(), Tally()
    errors: list[str] = []
    for record in records:
        is_flow = "flow" in record
        texts = record["flow"] if is_flow else [record["text"]]
        docs = [parser.nlp(t) for t in texts]
        gold_preds: list[list[FramePrediction]] = [[] for _ in docs]
        for f in record["frames"]:
            k = f.get("item", 0)
            span = locate_text(texts[k], f["target"])
            target = parser.identifier.target_at(docs[k], span, f.get("lu"))
            gold_preds[k].append(FramePrediction(target, f["frame"], f.get("lu") or target.lu,
                                                 1.0, ()))
        parsed = parser.parse_docs(docs, flow=is_flow, predictions=gold_preds)
        kinds.add(parsed.kind == record.get("type", "task"))
        by_key = {((f.item or 0), f.target): f for f in parsed.frames}

        def head_at(item: int, ref: str, docs=docs, texts=texts) -> tuple[int, int]:
            tok = head_token(docs[item], locate_text(texts[item], ref))
            return item, tok.idx

        for f in record["frames"]:
            k = f.get("item", 0)
            mine = by_key.get((k, locate_text(texts[k], f["target"])))
            if mine is None:
                continue
            for name, where in (f.get("recovered") or {}).items():
                gold = head_at(where.get("item", 0), where["span"])
                el = mine.role(name)
                ok = el is not None and el.recovered_from is not None and (
                    (el.recovered_from.item or 0), el.head[0]) == gold
                recovered.add(ok)
                if not ok:
                    errors.append(f"{record['id']} recover {f['frame']}.{name}: gold "
                                  f"{where['span']!r}, got {el.text if el else None!r}")
            for name in f.get("unspecified") or ():
                el = mine.role(name)
                unspecified.add(el is None)
                if el is not None:
                    errors.append(f"{record['id']} unspecified {f['frame']}.{name}: got "
                                  f"{el.text!r} ({el.rule})")
            for name, where in (f.get("refers") or {}).items():
                gold = head_at(where.get("item", k), where["span"])
                el = mine.role(name)
                ok = False
                if el is not None and el.refers_to is not None:
                    item = el.refers_to.item or 0
                    tok = head_token(docs[item], el.refers_to.span)
                    ok = tok is not None and (item, tok.idx) == gold
                pronouns.add(ok)
                if not ok:
                    got = (texts[el.refers_to.item or 0][slice(*el.refers_to.span)]
                           if el is not None and el.refers_to is not None else None)
                    errors.append(f"{record['id']} pronoun {f['frame']}.{name}: gold "
                                  f"{where['span']!r}, got {got!r}")
    both = Tally(recovered.right + unspecified.right, recovered.total + unspecified.total)
    return {"recovery": both.as_dict(), "recovered_roles": recovered.as_dict(),
            "unspecified_roles": unspecified.as_dict(), "pronouns": pronouns.as_dict(),
            "task_desire": kinds.as_dict(), "errors": errors}
