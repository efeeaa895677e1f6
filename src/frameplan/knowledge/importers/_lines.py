"""Line-numbered reading shared by all importers and the knowledge tables, so every error
names file and line."""

from __future__ import annotations

import json
from collections.abc import Iterator
from pathlib import Path
from typing import NoReturn

from frameplan.errors import Errors, ImportFormatError


def fail(path: Path, line: int, reason: str) -> NoReturn:
    raise ImportFormatError(Errors.E302.format(path=path, line=line, reason=reason),
                            path=str(path), line=line)


def numbered_lines(path: Path) -> Iterator[tuple[int, str]]:
    """(line number, text without the newline) for each line, decoding UTF-8 strictly."""
    with path.open("rb") as fh:
        for number, raw in enumerate(fh, start=1):
            try:
                text = raw.decode("utf-8")
            except UnicodeDecodeError as exc:
                fail(path, number, f"not valid UTF-8 ({exc.reason} at byte {exc.start})")
            if number == 1:
                text = text.removeprefix("\ufeff")
            yield number, text.rstrip("\r\n")


def tsv_rows(path: Path, fields: tuple[int, int | None], shape: str
             ) -> Iterator[tuple[int, list[str]]]:
    """(line number, stripped fields) of each row of a tab-separated file, with between
    ``fields[0]`` and ``fields[1]`` (None: any number) fields. Blank lines and ``#`` lines
    are skipped, trailing tabs ignored; an empty field between others, or a wrong number
    of fields, is an error naming the line; ``shape`` says what a row should be."""
    low, high = fields
    for number, text in numbered_lines(path):
        if not text.strip() or text.lstrip().startswith("#"):
            continue
        row = [f.strip() for f in text.split("\t")]
        while row and not row[-1]:
            row.pop()
        if "" in row:
            fail(path, number, f"field {row.index('') + 1} is empty")
        if len(row) < low or (high is not None and len(row) > high):
            fail(path, number, f"expected {shape}, found {len(row)} field"
                               f"{'s' if len(row) != 1 else ''} (is the separator a tab?)")
        yield number, row


def json_lines(path: Path) -> Iterator[tuple[int, dict]]:
    """(line number, object) for each non-blank line of a JSONL file."""
    for number, text in numbered_lines(path):
        if not text.strip():
            continue
        try:
            obj = json.loads(text)
        except json.JSONDecodeError as exc:
            fail(path, number, f"invalid JSON ({exc.msg}, column {exc.colno})")
        if not isinstance(obj, dict):
            fail(path, number, f"expected a JSON object, found {type(obj).__name__}")
        yield number, obj


def required_str(path: Path, line: int, obj: dict, key: str) -> str:
    value = obj.get(key)
    if not isinstance(value, str) or not value.strip():
        fail(path, line, f"field {key!r} must be a non-empty string")
    return value.strip()


def required_str_list(path: Path, line: int, obj: dict, key: str) -> list[str]:
    value = obj.get(key)
    if not isinstance(value, list) or not value:
        fail(path, line, f"field {key!r} must be a non-empty list of strings")
    for i, item in enumerate(value):
        if not isinstance(item, str) or not item.strip():
            fail(path, line, f"field {key!r} item {i} must be a non-empty string")
    return [item.strip() for item in value]
