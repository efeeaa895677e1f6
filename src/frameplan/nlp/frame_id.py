"""FrameIdentifier: find the targets of a parsed sentence and choose each one's frame."""

from __future__ import annotations

import os
from collections.abc import Sequence
from importlib import resources
from pathlib import Path

from frameplan.knowledge.lexicon import Lexicon
from frameplan.nlp.featurize import TargetRef, features_for, head_of, tokens_in
from frameplan.nlp.frame_model import FrameModel
from frameplan.nlp.targets import identify_targets
from frameplan.types import FramePrediction, Span, Target

MODEL_FILE = "frameid.npz"


def shipped_model_path() -> Path:
    """The model trained by frameplan's developers and shipped inside the package."""
    return Path(str(resources.files("frameplan.nlp.models").joinpath(MODEL_FILE)))


class FrameIdentifier:
    """Targets and frames for parsed sentences, from a trained FrameModel and the lexicon."""

    def __init__(self, model: FrameModel, lexicon: Lexicon) -> None:
        self.model = model
        self.lexicon = lexicon
        self.index = model.index(lexicon)

    @classmethod
    def load(cls, lexicon: Lexicon, path: str | os.PathLike[str] | None = None
             ) -> FrameIdentifier:
        return cls(FrameModel.load(path or shipped_model_path()), lexicon)

    def targets(self, doc) -> list[Target]:
        return identify_targets(doc, self.index)

    def target_at(self, doc, span: Span, lu: str | None = None) -> Target:
        """A target given by its character span (and optionally its LU, "put.v")."""
        tokens = tokens_in(doc, span)
        if not tokens:
            raise ValueError(f"target {list(span)} covers no word of the sentence")
        head = head_of(tokens)
        if lu is not None:
            lemma, _, pos = lu.rpartition(".")
        else:
            found = next((t for t in self.targets(doc) if t.head == head), None)
            lemma, pos = (found.lemma, found.pos) if found else (doc[head].lemma_.lower(),
                                                               _pos_letter(doc[head]))
        return Target(span, head, lemma.lower(), pos)

    def classify(self, context, target: Target) -> FramePrediction:
        """The prediction for ``target`` given its hashed context features."""
        candidates = self.index.candidates(target.lemma, target.pos)
        if not candidates:
            return FramePrediction(target, None, None, 0.0, ())
        ranked = self.model.probabilities(context, candidates, target.lu)
        frame, score, lu = ranked[0]
        source = next(c.relation for c in candidates if c.frame == frame and c.lu == lu)
        return FramePrediction(target, frame, lu, score,
                               tuple((f, round(p, 6)) for f, p, _ in ranked), source)

    def predict_target(self, doc, target: Target) -> FramePrediction:
        ref = TargetRef(target.span, target.lemma, target.pos)
        context = features_for(doc, ref, self.model.supersenses, by_chars=True)
        return self.classify(context, target)

    def predict(self, doc, targets: Sequence[Target] | None = None) -> list[FramePrediction]:
        """Predictions for ``targets`` (found automatically when None), in text order."""
        chosen = self.targets(doc) if targets is None else sorted(targets, key=lambda t: t.span)
        return [self.predict_target(doc, t) for t in chosen]


_POS = {"VERB": "v", "AUX": "v", "NOUN": "n", "PROPN": "n", "ADJ": "a", "ADV": "adv",
        "ADP": "prep", "NUM": "num", "PRON": "pron", "SCONJ": "c", "CCONJ": "c", "INTJ": "intj",
        "DET": "art"}


def _pos_letter(token) -> str:
    return _POS.get(token.pos_, "n")
