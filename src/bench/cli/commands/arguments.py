"""argparse types shared by every subcommand: one definition of each rule.

A value a type rejects is a usage error (one line, exit 2); a path that cannot
be written is bad input naming the path (one line, exit 2), both before any work.
Nothing here imports numpy, sympy, mujoco or rerun: the options are registered on
every start, ``bench --help`` included.
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import tomllib
from collections.abc import Callable
from pathlib import Path

from bench.outputs import checked_output_file, checked_output_folder
from bench.spec import budgets
from bench.spec.errors import BenchInputError


def integer_at_least(low: int, limit: budgets.Limit | None = None, noun: str = "") -> Callable[[str], int]:
    """An integer >= ``low`` (and within ``limit``, a budget of :mod:`bench.spec.budgets`, counting ``noun``)."""
    def parse(text: str) -> int:
        try:
            value = int(text) if len(text) <= 30 else int("x")  # int() of a million digits is slow: no count has 30
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected an integer, got {clip(text)!r}") from None
        if value < low:
            raise argparse.ArgumentTypeError(f"must be >= {low}, got {value}")
        if limit is not None and (problem := budgets.at_most(limit, value, noun)):
            raise argparse.ArgumentTypeError(f"{problem}: {limit.what}")
        return value
    return parse


def clip(text: str, limit: int = 40) -> str:
    return text if len(text) <= limit else text[:limit] + "…"


non_negative = integer_at_least(0)
positive = integer_at_least(1)
seed = integer_at_least(0)  # numpy's generators take non-negative seeds
streamed_samples = integer_at_least(0, budgets.SAMPLES, "samples")  # swept in chunks: time, not memory
held_samples = integer_at_least(0, budgets.HELD_SAMPLES, "samples")  # every state held at once
workers = integer_at_least(1, budgets.WORKERS, "workers")



def finite_number(positive_only: bool) -> Callable[[str], float]:
    """A finite number, > 0 or >= 0."""
    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
        if not math.isfinite(value) or value < 0 or (positive_only and value == 0):
            raise argparse.ArgumentTypeError(f"must be a finite number {'>' if positive_only else '>='} 0, got {clip(text)}")
        if budgets.over(budgets.MAGNITUDE, value):
            raise argparse.ArgumentTypeError(f"{value:.3g} is out of range (at most {budgets.MAGNITUDE.value:g}: "
                                             f"{budgets.MAGNITUDE.what})")
        return value
    return parse


positive_number = finite_number(positive_only=True)
non_negative_number = finite_number(positive_only=False)


def output_file(what: str) -> Callable[[str], Path]:
    """A file to write (its folder must exist; it must not be a folder)."""
    return lambda text: checked_output_file(Path(text), what)


def output_folder(text: str) -> Path:
    """A folder to write files into (made if missing, when its parent exists)."""
    return checked_output_folder(Path(text))


MODELS_DIR = Path(__file__).resolve().parents[4] / "models"  # = bench.spec.robot_spec.MODELS_DIR (a test checks)
MODEL_KINDS = {"mujoco": "an MJCF model", "robot": "a URDF model"}  # root element -> what the file is


def shipped_arms() -> list[str]:
    """The arms shipped in ``models/`` (= bench.spec.robot_spec.available_arms(), without importing it)."""
    return sorted(p.stem for p in MODELS_DIR.glob("*.toml"))


def arm_title(name: str) -> str:
    """A shipped arm's title, read from its spec's TOML alone (following ``extends``), for ``--list``."""
    path, seen = MODELS_DIR / f"{name}.toml", set()
    while path not in seen:
        seen.add(path)
        try:
            raw = tomllib.loads(path.read_text())
        except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError):
            return ""
        if isinstance(raw.get("title"), str):
            return raw["title"]
        if not isinstance(raw.get("extends"), str):
            break
        path = (path.parent / raw["extends"]).resolve()
    return name


def model_kind(path: Path) -> str | None:
    """What ``path`` is if it is an XML robot model (MJCF, URDF) or another XML file, else None (maybe a spec)."""
    from bench.engine.model_files import read_head, root_element

    head = read_head(path)
    if head is None:
        return None
    if not head.lstrip(b" \t\r\n").startswith(b"<") and path.suffix.lower() not in (".xml", ".urdf", ".mjcf"):
        return None  # a spec (TOML) starts with a comment, a table or a key, never with '<'
    return MODEL_KINDS.get(root_element(path) or "", "an XML file")


def vendor_spec(text: str) -> str:
    """``bench audit``'s SPEC: an ARM (see :func:`arm`), or the name of a vendor spec in ``models/vendor/``
    (resolved by ``load_spec(..., vendor=True)``), which a ``NAME.toml`` in the current folder does not hide."""
    path = Path(text)
    if path.suffix != ".toml" and not path.exists() and text not in shipped_arms() \
            and (MODELS_DIR / "vendor" / f"{text}.toml").is_file():
        return text
    return arm(text)


def arm(text: str) -> str:
    """An ARM argument: a shipped arm's name or a spec's path.

    A robot model (MJCF, URDF) passed where its spec belongs is bad input saying so. A
    name that is not a shipped arm but is ``NAME.toml`` in the current folder means that
    file (said on stderr).
    """
    path = Path(text)
    if path.suffix == ".toml" or path.exists():
        kind = model_kind(path) if path.is_file() else None
        if kind is not None:
            raise BenchInputError(path, f"this is {kind}, not a spec: pass the spec (.toml) that maps it")
        return text
    if text in shipped_arms():
        return text
    local = Path(f"{text}.toml")
    if local.is_file():
        sys.stderr.write(f"bench: using {os.path.join('.', local)}\n")
        return str(local)
    return text
