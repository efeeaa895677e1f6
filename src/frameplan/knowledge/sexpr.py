"""A small s-expression reader for frameplan's Lisp-like knowledge files (.rfn, .am).

Both formats share one reader so that they share one syntax: parentheses, bare atoms,
double-quoted strings and ``;`` comments to the end of the line. Every node remembers the
line and column where it starts, so that validation errors can point into the file.
"""

from __future__ import annotations

from dataclasses import dataclass

from frameplan.errors import KnowledgeFileError


@dataclass(frozen=True)
class Atom:
    """A bare word such as ``define``, ``?Theme`` or ``take.v``."""

    text: str
    line: int
    col: int


@dataclass(frozen=True)
class String:
    """A double-quoted string (escapes: ``\\"`` and ``\\\\``)."""

    text: str
    line: int
    col: int


@dataclass(frozen=True)
class SList:
    """A parenthesised list of nodes."""

    items: tuple[Node, ...]
    line: int
    col: int

    @property
    def head(self) -> str | None:
        """The first item's text when it is an atom (the list's keyword), else None."""
        return self.items[0].text if self.items and isinstance(self.items[0], Atom) else None


Node = Atom | String | SList

_DELIMITERS = set("();\"")


def read(text: str, path: str) -> tuple[Node, ...]:
    """All top-level nodes of ``text``; a syntax error names ``path``, line and column."""
    text = text.removeprefix("\ufeff")
    stack: list[tuple[list[Node], int, int]] = [([], 0, 0)]
    i, line, col = 0, 1, 1
    n = len(text)
    while i < n:
        ch = text[i]
        if ch == "\n":
            i, line, col = i + 1, line + 1, 1
        elif ch.isspace():
            i, col = i + 1, col + 1
        elif ch == ";":
            while i < n and text[i] != "\n":
                i += 1
        elif ch == "(":
            stack.append(([], line, col))
            i, col = i + 1, col + 1
        elif ch == ")":
            if len(stack) == 1:
                raise KnowledgeFileError.at(path, line, col, "unexpected ')'")
            items, l0, c0 = stack.pop()
            stack[-1][0].append(SList(tuple(items), l0, c0))
            i, col = i + 1, col + 1
        elif ch == '"':
            start_line, start_col = line, col
            i, col = i + 1, col + 1
            chars: list[str] = []
            while True:
                if i >= n:
                    raise KnowledgeFileError.at(path, start_line, start_col,
                                                "string is not closed")
                c = text[i]
                if c == "\\" and i + 1 < n and text[i + 1] in '"\\':
                    chars.append(text[i + 1])
                    i, col = i + 2, col + 2
                    continue
                if c == '"':
                    i, col = i + 1, col + 1
                    break
                if c == "\n":
                    line, col = line + 1, 0
                chars.append(c)
                i, col = i + 1, col + 1
            stack[-1][0].append(String("".join(chars), start_line, start_col))
        else:
            start = i
            while i < n and not text[i].isspace() and text[i] not in _DELIMITERS:
                i += 1
            stack[-1][0].append(Atom(text[start:i], line, col))
            col += i - start
    if len(stack) > 1:
        _, l0, c0 = stack[-1]
        raise KnowledgeFileError.at(path, l0, c0, "'(' is never closed")
    return tuple(stack[0][0])
