"""Where a JSON pointer's value starts in a JSON text (line and column, 1-based).

Python's json module forgets positions once a document is read; a world file's validation
error is found on the parsed value, by JSON pointer, and this walk of the (already valid)
text turns the pointer back into a place in the file.
"""

from __future__ import annotations

import json
import re
from json.decoder import scanstring

_SPACE = re.compile(r"[ \t\n\r]*")
_SCALAR = re.compile(r"-?(?:0|[1-9]\d*)(?:\.\d+)?(?:[eE][-+]?\d+)?|true|false|null")


def locate(text: str, pointer: str) -> tuple[int, int]:
    """(line, column) of the value at ``pointer`` (RFC 6901), or of the deepest existing
    value on its path; (1, 1) when ``text`` is not JSON."""
    keys = [k.replace("~1", "/").replace("~0", "~") for k in pointer.split("/")[1:]]
    try:
        offset = _find(text, _skip(text, 0), keys)
    except (ValueError, IndexError, json.JSONDecodeError):
        offset = 0
    line = text.count("\n", 0, offset) + 1
    return line, offset - (text.rfind("\n", 0, offset) + 1) + 1


def _skip(text: str, i: int) -> int:
    return _SPACE.match(text, i).end()


def _find(text: str, i: int, keys: list[str]) -> int:
    """Offset of the value at ``keys`` below the value starting at ``i``."""
    if not keys:
        return i
    want, rest = keys[0], keys[1:]
    if text[i] == "{":
        i = _skip(text, i + 1)
        while text[i] != "}":
            key, i = scanstring(text, i + 1)
            i = _skip(text, _skip(text, i) + 1)  # past ':'
            if key == want:
                return _find(text, i, rest)
            i = _skip(text, _end(text, i))
            if text[i] == ",":
                i = _skip(text, i + 1)
        return i
    if text[i] == "[":
        index = int(want) if want.isdigit() else -1
        i = _skip(text, i + 1)
        n = 0
        while text[i] != "]":
            if n == index:
                return _find(text, i, rest)
            i = _skip(text, _end(text, i))
            if text[i] == ",":
                i = _skip(text, i + 1)
            n += 1
        return i
    return i


def _end(text: str, i: int) -> int:
    """Offset just past the value starting at ``i``."""
    c = text[i]
    if c == '"':
        return scanstring(text, i + 1)[1]
    if c in "{[":
        close = "}" if c == "{" else "]"
        i = _skip(text, i + 1)
        while text[i] != close:
            if c == "{":
                i = _skip(text, scanstring(text, i + 1)[1])
                i = _skip(text, i + 1)
            i = _skip(text, _end(text, i))
            if text[i] == ",":
                i = _skip(text, i + 1)
        return i + 1
    match = _SCALAR.match(text, i)
    if match is None:
        raise ValueError(f"not JSON at offset {i}")
    return match.end()
