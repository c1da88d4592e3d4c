"""The shell examples of the documentation site, read out of its Markdown pages so a test can run them.

A ``console`` block is an example: each line ``$ COMMAND`` (continued by a trailing ``\\``) is run with
bash, and the lines after it, up to the next ``$``, are the output it must print (stdout and stderr
together). In the shown output ``...`` stands for any text: within a line, any characters; alone on a
line, any number of lines — that is how a page masks figures that depend on the machine (timings,
sizes). A comment ``# exit N`` on the command gives its expected exit code (default 0).

A comment line right before the block's fence tags it:

    <!-- docs: slow -->            run only by ``pytest -m slow`` (CI runs it: .ci/run), wherever the page
                                   (tests/test_docs.py runs a few pages' examples in the suite, the rest so too)
    <!-- docs: not run: REASON --> never run (the test suite itself, a display) — counted and listed

A ``python`` block is an example too: it is run whole with the suite's interpreter (exit 0 expected).
Every other block that looks like a shell command (a line starting with ``$ `` or ``bench ``, fenced or
indented) is an error: an example that is not run could rot.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

FENCE = re.compile(r"^ *```(?P<lang>[\w+-]*)")
TAG = re.compile(r"<!-- docs: (?P<tag>slow|not run: .+?) -->")
EXIT = re.compile(r"#.*?\bexit (?P<code>\d+)\b")
SHELL_LIKE = re.compile(r"^\s*(\$ |bench )")
INDENTED_SHELL = re.compile(r"^    (\$ )?bench ")


@dataclass(frozen=True)
class Command:
    """One ``$`` line of an example, its expected exit code and shown output (empty: not checked)."""

    text: str
    exit_code: int
    shown: tuple[str, ...]


@dataclass(frozen=True)
class Example:
    """A ``console`` block of a page: where it is, its tag and its commands."""

    page: Path
    line: int
    tag: str
    commands: tuple[Command, ...]
    language: str = "console"

    @property
    def name(self) -> str:
        return f"{self.page.as_posix()}:{self.line}"


class NotAnExample(ValueError):
    """A block that looks like a shell example but is not a ``console`` block."""


def _commands(lines: list[str]) -> tuple[Command, ...]:
    commands: list[Command] = []
    i = 0
    while i < len(lines):
        if not lines[i].startswith("$ "):
            raise NotAnExample(f"output line {lines[i]!r} before any '$ ' command")
        text = lines[i][2:]
        while text.endswith("\\") and i + 1 < len(lines):
            i += 1
            text = text + "\n" + lines[i]  # bash reads the backslash-newline as one line
        i += 1
        shown = []
        while i < len(lines) and not lines[i].startswith("$ "):
            shown.append(lines[i])
            i += 1
        while shown and not shown[-1].strip():
            shown.pop()
        code = EXIT.search(text.splitlines()[-1])
        commands.append(Command(text, int(code["code"]) if code else 0, tuple(shown)))
    return tuple(commands)


def examples(page: Path, root: Path) -> list[Example]:
    """The ``console`` blocks of ``page`` (a path under ``root``), in order; raises NotAnExample on a
    shell-looking block of another language."""
    lines = page.read_text(encoding="utf-8").splitlines()
    found: list[Example] = []
    i = 0
    while i < len(lines):
        fence = FENCE.match(lines[i])
        if not fence:
            if INDENTED_SHELL.match(lines[i]) and (i == 0 or not lines[i - 1].strip()):
                raise NotAnExample(f"{page.relative_to(root)}:{i + 1}: an indented shell command: "
                                   "write it as a console block, so that it is run")
            i += 1
            continue
        start, indent = i, len(lines[i]) - len(lines[i].lstrip())
        body: list[str] = []
        i += 1
        while i < len(lines) and not lines[i].strip().startswith("```"):
            body.append(lines[i][indent:])
            i += 1
        i += 1
        previous = lines[start - 1] if start else ""
        tag = TAG.search(previous)
        where = f"{page.relative_to(root)}:{start + 1}"
        if fence["lang"] == "console":
            try:
                commands = _commands(body)
            except NotAnExample as e:
                raise NotAnExample(f"{where}: {e}") from None
            found.append(Example(page.relative_to(root), start + 1, tag["tag"] if tag else "", commands))
        elif fence["lang"] == "python":
            found.append(Example(page.relative_to(root), start + 1, tag["tag"] if tag else "",
                                 (Command("\n".join(body), 0, ()),), "python"))
        elif any(SHELL_LIKE.match(b) for b in body):
            raise NotAnExample(f"{where}: a shell command in a '{fence['lang'] or 'plain'}' block: "
                               "write it as a console block, so that it is run")
    return found


def pattern(shown: tuple[str, ...]) -> re.Pattern[str]:
    """The regular expression the output must match in full: ``...`` is any text within a line (a line
    of its own: any lines), everything else literal, trailing spaces ignored. No wildcard crosses a
    line inside a line, so matching stays linear."""
    parts = []
    for line in shown:
        if line.strip() == "...":
            parts.append(r"(?:[^\n]*\n)*?")
        else:
            parts.append("[^\n]*?".join(re.escape(p) for p in line.rstrip().split("...")) + r"\n")
    return re.compile("".join(parts))


def normalized(output: str) -> str:
    """Output as compared: trailing spaces and blank lines dropped, ending in one newline."""
    lines = [line.rstrip() for line in output.splitlines()]
    while lines and not lines[-1]:
        lines.pop()
    return "".join(line + "\n" for line in lines)


def matches(shown: tuple[str, ...], output: str) -> bool:
    """True if ``output`` is what ``shown`` shows (or nothing is shown)."""
    return not shown or pattern(shown).fullmatch(normalized(output)) is not None
