"""frameplan as a spaCy pipeline component: ``nlp.add_pipe("frameplan_frames")``.

After spaCy's parser, the component identifies frames and fills their roles (with pronouns
resolved and missing roles recovered across the clauses of the text), and sets
``doc._.frames`` (a tuple of :class:`frameplan.types.FrameInstance`) and
``doc._.instruction_type`` ("task" or "desire"). The factory is registered with spaCy
through the ``spacy_factories`` entry point, so importing frameplan first is not needed.
"""

from __future__ import annotations

from spacy.language import Language
from spacy.tokens import Doc

from frameplan.nlp.smr import SemanticParser

for _name in ("frames", "instruction_type"):
    if not Doc.has_extension(_name):
        Doc.set_extension(_name, default=None)


class FramesComponent:
    """Frames and roles for each doc; the models load once, when the pipe is added."""

    def __init__(self, nlp: Language, name: str, model: str | None = None,
                 data_dir: str | None = None) -> None:
        self.name = name
        self.parser = SemanticParser.load(nlp, model=model, data_dir=data_dir)

    def __call__(self, doc: Doc) -> Doc:
        if not doc.has_annotation("DEP"):
            raise ValueError(f"{self.name} needs a dependency parse: add it after 'parser'")
        parsed = self.parser.parse_docs([doc], flow=False)
        doc._.frames = parsed.frames
        doc._.instruction_type = parsed.kind
        return doc


@Language.factory("frameplan_frames", default_config={"model": None, "data_dir": None},
                  requires=["token.dep", "token.lemma"],
                  assigns=["doc._.frames", "doc._.instruction_type"])
def make_frames_component(nlp: Language, name: str, model: str | None,
                          data_dir: str | None) -> FramesComponent:
    return FramesComponent(nlp, name, model, data_dir)
