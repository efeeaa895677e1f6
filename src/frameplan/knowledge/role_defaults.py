"""Defaults for frame elements an instruction leaves unsaid, read from ``role_defaults.tsv``.

"Bring the coke" means to the speaker; "take the coke" means from where it is; "wait"
means where the robot is. These are
conventions of the frames, not of a world, so they are data; grounding applies them.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

from frameplan.knowledge.importers._lines import fail, tsv_rows
from frameplan.knowledge.lexicon import Lexicon

USER_DEFAULT = "user"
HERE_DEFAULT = "here"
HOLDER_PREFIX = "holder:"
_SHAPE = "frame<TAB>element<TAB>default (user, here or holder:Element)"


@dataclass(frozen=True)
class RoleDefault:
    frame: str  # a frame name or "*"
    element: str
    default: str  # USER_DEFAULT, HERE_DEFAULT or "holder:Element"

    @property
    def holder_of(self) -> str | None:
        """The element whose entity's holder is the default, or None (the user, here)."""
        return self.default.removeprefix(HOLDER_PREFIX) \
            if self.default.startswith(HOLDER_PREFIX) else None


@dataclass(frozen=True)
class RoleDefaults:
    entries: tuple[RoleDefault, ...]

    def for_frame(self, frame: str) -> dict[str, RoleDefault]:
        """element → default for ``frame``, its own lines over the ``*`` lines."""
        out = {d.element: d for d in self.entries if d.frame == "*"}
        out.update({d.element: d for d in self.entries if d.frame == frame})
        return out


def role_defaults_path() -> Path:
    return Path(str(resources.files("frameplan.knowledge.data").joinpath("role_defaults.tsv")))


def load_role_defaults(path: str | os.PathLike[str] | None = None,
                       lexicon: Lexicon | None = None) -> RoleDefaults:
    path = Path(path) if path is not None else role_defaults_path()
    entries = []
    for number, (frame, element, default) in tsv_rows(path, (3, 3), _SHAPE):
        if default not in (USER_DEFAULT, HERE_DEFAULT) and not (
                default.startswith(HOLDER_PREFIX) and len(default) > len(HOLDER_PREFIX)):
            fail(path, number, f"default {default!r} is not user, here or holder:Element")
        if lexicon is not None and frame != "*":
            if frame not in lexicon.frames:
                fail(path, number, f"unknown FrameNet frame {frame!r}")
            names = {fe.name for fe in lexicon.frames[frame].elements}
            for name in (element, default.removeprefix(HOLDER_PREFIX)):
                if name not in (USER_DEFAULT, HERE_DEFAULT) and name not in names:
                    fail(path, number, f"{name} is not an element of {frame}")
        entries.append(RoleDefault(frame, element, default))
    return RoleDefaults(tuple(entries))
