"""JSON Schemas (draft 2020-12) of the ``--json`` documents, one file per command, written by hand.

``COMMAND.json`` describes what ``bench COMMAND --json`` prints; ``common.json`` holds the
definitions several of them share (a check, a state, a matrix), referenced as
``common.json#/$defs/NAME``. Every object of a fixed shape says ``additionalProperties: false``,
so a key added to an output without its schema entry fails ``tests/test_json_schemas.py``.
Standard library only: validating needs the ``jsonschema`` package (the ``test`` extra).
"""

from __future__ import annotations

import json
from functools import cache
from pathlib import Path

FOLDER = Path(__file__).resolve().parent
COMMANDS = ("validate", "check", "singularities", "derive", "drives", "mutate", "inspect", "audit")
COMMON = "common"


def path(name: str) -> Path:
    """The schema file of a command (or of ``common``)."""
    if name not in (*COMMANDS, COMMON):
        raise KeyError(f"no JSON schema {name!r} (commands with --json: {', '.join(COMMANDS)})")
    return FOLDER / f"{name}.json"


@cache
def _read(name: str) -> dict:
    return json.loads(path(name).read_text(encoding="utf-8"))


def load(name: str) -> dict:
    """The schema of a command (or ``common``), as parsed from its file (a fresh copy)."""
    return json.loads(json.dumps(_read(name)))


def resolve(ref: str, within: str) -> dict:
    """The schema a ``$ref`` in the schema file ``within`` points to: ``#/$defs/X`` or ``FILE.json#/$defs/X``."""
    file, _, pointer = ref.partition("#")
    node: object = _read(file.removesuffix(".json") if file else within)
    for part in filter(None, pointer.split("/")):
        node = node[part.replace("~1", "/").replace("~0", "~")]  # type: ignore[index]
    return node  # type: ignore[return-value]
