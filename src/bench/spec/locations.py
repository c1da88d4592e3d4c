"""The line of a key in a TOML file's text (tomllib gives no positions).

A careful text search: the table is found by its headers (the n-th ``[[dh]]``, then within it the
m-th ``[[dh.sub]]``, ...) or, for an inline table, by the ``name = {`` line of its parent; the key
by a line that starts ``key =`` (or ``key.``) there. Whenever the search is not certain — no match,
several matches, a table written in a form it does not follow — the answer is ``None``: a message
without a line is better than one with the wrong line.
"""

from __future__ import annotations

import bisect
import functools
import re
from collections.abc import Iterator
from dataclasses import dataclass

from bench.spec.schema import Step

_NAME = r'(?:[A-Za-z0-9_-]+|"[^"\n]*"|\'[^\'\n]*\')'
_HEADER = re.compile(rf"^\s*(\[\[?)\s*({_NAME}(?:\s*\.\s*{_NAME})*)\s*\]\]?\s*(?:#.*)?$")


@dataclass(frozen=True)
class _Header:
    line: int  # 0-based
    name: str  # dotted, unquoted
    array: bool


@dataclass(frozen=True)
class _Index:
    """A TOML text's lines and table headers, with the headers by line and by name for look-ups."""

    lines: tuple[str, ...]
    headers: tuple[_Header, ...]
    header_lines: tuple[int, ...]
    by_name: dict[tuple[str, bool], tuple[int, ...]]  # (name, array) -> the lines of its headers, in order

    def within(self, start: int, end: int) -> Iterator[_Header]:
        """The headers strictly between lines ``start`` and ``end``, in order (lazily: the first is often enough)."""
        first, last = bisect.bisect_right(self.header_lines, start), bisect.bisect_left(self.header_lines, end)
        return (self.headers[k] for k in range(first, last))

    def named(self, name: str, array: bool, start: int, end: int) -> tuple[int, ...]:
        """The lines of the headers ``[name]`` (``[[name]]``) strictly between lines ``start`` and ``end``, by
        bisection: a file of 10 000 ``[[waypoints]]`` asks for each one's lines (it was quadratic)."""
        lines = self.by_name.get((name, array), ())
        return lines[bisect.bisect_right(lines, start):bisect.bisect_left(lines, end)]

    def next_line(self, start: int, end: int) -> int:
        """The first header's line after ``start`` (``end`` if none comes before it)."""
        k = bisect.bisect_right(self.header_lines, start)
        return min(self.header_lines[k], end) if k < len(self.header_lines) else end


@functools.lru_cache(maxsize=4)
def _parsed(text: str) -> _Index:
    """Read once per text: a file of 2 000 claims asks for 10 000 keys' lines (it was quadratic)."""
    lines = tuple(text.splitlines())
    headers = tuple(_headers(lines))
    by_name: dict[tuple[str, bool], list[int]] = {}
    for h in headers:
        by_name.setdefault((h.name, h.array), []).append(h.line)
    return _Index(lines, headers, tuple(h.line for h in headers), {n: tuple(v) for n, v in by_name.items()})


def _headers(lines: tuple[str, ...]) -> list[_Header]:
    found = []
    for number, text in enumerate(lines):
        match = _HEADER.match(text)
        if match and (match.group(1) == "[[") == text.rstrip().split("#")[0].rstrip().endswith("]]"):
            parts = [p.strip().strip("\"'") for p in re.split(r"\s*\.\s*", match.group(2))]
            found.append(_Header(number, ".".join(parts), match.group(1) == "[["))
    return found


def _key_pattern(key: str) -> str:
    return rf"(?:{re.escape(key)}|\"{re.escape(key)}\"|'{re.escape(key)}')"


def _extent(index: _Index, steps: tuple[Step, ...]) -> tuple[int, int] | None:
    """(header line, end) of the table at ``steps`` written with headers; (-1, n_lines) for the top level."""
    start, end, prefix = -1, len(index.lines), ""
    for number, (name, position) in enumerate(steps):
        prefix = f"{prefix}.{name}" if prefix else name
        matches = index.named(prefix, position is not None, start, end)  # a slice of a tuple: lines only
        if (position is None and not matches and number < len(steps) - 1
                and any(h.name.startswith(prefix + ".") for h in index.within(start, end))):
            continue  # a super-table written only through its sub-tables' headers: [arms.p8] without [arms]
        if position is None and len(matches) != 1 or position is not None and position >= len(matches):
            return None
        line = matches[position or 0]
        after = next((h.line for h in index.within(line, end)
                      if h.name == prefix or not h.name.startswith(prefix + ".")), end)
        start, end = line, after
    return start, end


def _direct(index: _Index, start: int, end: int) -> range:
    """The lines of a table's own keys: after its header, up to the next header."""
    return range(start + 1, index.next_line(start, end))


def _only(lines: list[str], where: range, pattern: str) -> int | None:
    hits = [i for i in where if re.match(pattern, lines[i])]
    return hits[0] if len(hits) == 1 else None


def key_line(text: str, steps: tuple[Step, ...], key: str) -> int | None:
    """1-based line of ``key`` in the table at ``steps`` of a TOML text, or None when not certain."""
    index = _parsed(text)
    lines = index.lines
    extent = _extent(index, steps)
    if extent is not None:
        start, end = extent
        hit = _only(lines, _direct(index, start, end), rf"^\s*{_key_pattern(key)}\s*[=.]")
        if hit is None:  # a table written as its own header: [mapping.tool], [[bodies]] for a top-level key
            prefix = ".".join([name for name, _ in steps] + [key])
            sub = [h.line for h in index.within(start, end) if h.name == prefix or h.name.startswith(prefix + ".")]
            hit = sub[0] if sub else None
        return None if hit is None else hit + 1
    if steps and steps[-1][1] is None:  # an inline table: name = { ..., key = ... } on one line of its parent
        parent = _extent(index, steps[:-1])
        if parent is not None:
            name = _key_pattern(steps[-1][0])
            hit = _only(lines, _direct(index, *parent), rf"^\s*{name}\s*=\s*\{{(?:.*[{{,])?\s*{_key_pattern(key)}\s*=")
            if hit is None:
                hit = _only(lines, _direct(index, *parent), rf"^\s*{name}\s*\.\s*{_key_pattern(key)}\s*=")
            return None if hit is None else hit + 1
    return None
