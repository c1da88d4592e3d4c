"""The bench's budgets: every limit on the work one input may ask for, in one place.

Each limit is checked before the work it bounds (a size estimated before a number or an
expression is built, a count before a loop, samples × memory before any sample is drawn), and an
input over it is bad input naming the file or the option and the limit: ``bench: error: FILE:
key: … (at most N)``, exit 2. What the estimates cannot see is bounded by a clock: a claim that
takes longer than :data:`CLAIM_SECONDS` is undecided, "too costly", and the other claims go on.

:data:`LIMITS` lists them for the documentation (the README's Security section).
"""

from __future__ import annotations

import math
import os
import signal
import threading
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from typing import TypeVar

T = TypeVar("T")


def cores() -> int:
    """The cores this process may use: the most worker processes that can make a sweep faster."""
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)


@dataclass(frozen=True)
class Limit:
    """One budget: its value and what it counts."""

    value: int | float
    what: str  # "characters of one expression"

    def __int__(self) -> int:
        return int(self.value)


# -- files ---------------------------------------------------------------------------
TEXT_BYTES = Limit(16 << 20, "bytes of a spec, claims, problem or task file (16 MiB), read no further")
TOML_DEPTH = Limit(32, "nesting of tables and arrays in one TOML file")
EXTENDS = Limit(16, "specs in one extends chain")
# -- expressions (specs, claims, vendor specs) --------------------------------------
EXPRESSION_CHARACTERS = Limit(10_000, "characters of one expression")
EXPRESSION_DEPTH = Limit(100, "nesting depth of one expression's syntax tree")
EXPRESSION_NODES = Limit(20_000, "nodes of one expression with every name and derived parameter it uses written out")
NUMBER_BITS = Limit(10_000, "bits of an exact number's numerator or denominator (also of a power's or a product's result)")
NUMBER_EXPONENT = Limit(300, "|decimal exponent| of any number, written or computed (1e300; floats end near 1.8e308)")
FLOAT_DIGITS = Limit(100, "digits of precision of Float(x, digits)")
EXPONENT = Limit(64, "|numeric exponent| on a symbolic base, and the polynomial degree of an expression")
DIFF_ORDER = Limit(64, "total order of one diff(...) (an integer order, or a symbol repeated)")
EXPANSION_TERMS = Limit(200_000, "terms of one expanded product or power when a claim is decided exactly "
                                 "(estimated before expanding; past it: undecided, too costly)")
# -- counts -------------------------------------------------------------------------
JOINTS = Limit(32, "joints of one arm: rows of its DH table (a spec's, a chain's or a claims context's)")
SYMBOLIC_JOINTS = Limit(8, "joints (rows of its DH tables, branches included) of an arm derived symbolically "
                           "(bench check, bench derive): the derivations grow steeply with them; shipped arms have 7 at most")
ROWS = Limit(1_000, "entries of one array of tables in a spec ([[bodies]], [[chains]], [[loops]], [[actuators]], …) "
                    "and named [states]")
PARAMETERS = Limit(1_000, "[parameters] of one spec (or a claims context's parameters and names)")
CLAIMS = Limit(1_000, "[[claims]] of one file")
WAYPOINTS = Limit(10_000, "[[waypoints]] of one task file")
GRID_POINTS = Limit(10_000, "points of a --vary sweep (the product of its STEPS)")
# -- options ------------------------------------------------------------------------
SAMPLES = Limit(10**8, "states of a streamed sweep (bench validate: chunked, constant memory; time, not memory)")
HELD_SAMPLES = Limit(10**6, "states held in memory at once (bench audit, check, derive, mutate, record, singularities, "
                            "validate --align or --record)")
PATH_STEPS = Limit(100_000, "steps of a singularity path ([singularities.path] steps)")
TRAJECTORY_POINTS = Limit(10**6, "points of a recorded trajectory (--duration × --rate)")
TASK_SECONDS = Limit(100.0, "duration of a task (s): its last waypoint's t − its first's")
SEGMENT_SECONDS = Limit(1e-3, "shortest time between two waypoints (s): a shorter minimum-jerk segment's "
                              "accelerations overflow")
MAGNITUDE = Limit(1e12, "|value| of a spec's number, a waypoint's, a numeric option's or a swept value, in SI units")
WORKERS = Limit(max(4, 2 * cores()), "worker processes (twice the cores this process may use, at least 4)")
IN_FLIGHT_CHUNKS = Limit(4, "chunks queued per worker process at once (the rest are drawn as workers free up)")
# -- clocks -------------------------------------------------------------------------
CLAIM_SECONDS = Limit(10.0, "wall-clock seconds to read and judge one claim (then: undecided, too costly)")


# The largest |log2| of a number's magnitude: 2^1000 ≈ 1.07e301, so every number the estimates let through
# converts to a float (an exact 10**330 in generated code would be an OverflowError, not a value).
BINARY_EXPONENT = 1000
assert BINARY_EXPONENT >= NUMBER_EXPONENT.value * math.log2(10) and 2.0 ** BINARY_EXPONENT < 1.8e308


LIMITS: dict[str, Limit] = {name: value for name, value in globals().items() if isinstance(value, Limit)}


def over(limit: Limit, count: float) -> bool:
    """Whether ``count`` is past ``limit``."""
    return count > limit.value


def at_most(limit: Limit, count: float, noun: str) -> str | None:
    """The problem ("12 000 waypoints (at most 10 000)") if ``count`` is past ``limit``, else None."""
    if not over(limit, count):
        return None
    return f"{_count(count)} {noun} (at most {_count(limit.value)})"


def _count(number: float) -> str:
    if isinstance(number, int) or float(number).is_integer() and abs(number) < 1e15:
        return f"{int(number):,}"
    return f"{number:.3g}"


class OutOfTime(BaseException):
    """A piece of work ran past its wall-clock budget (a BaseException: no ``except Exception`` of a library
    under the bench swallows it). ``token`` names the deadline that ran out; :func:`within` catches its own only."""

    def __init__(self, seconds: float, token: object = None) -> None:
        self.seconds = seconds
        self.token = token
        super().__init__(f"over {seconds:g} s")


def within(seconds: float, work: Callable[[], T]) -> tuple[bool, T | None]:
    """``(True, work())`` if ``work`` ends within ``seconds`` of wall-clock time, else ``(False, None)``. An outer
    deadline that runs out meanwhile is not this one's to catch: its OutOfTime passes through."""
    token = object()
    try:
        with deadline(seconds, token):
            return True, work()
    except OutOfTime as exc:
        if exc.token is not token:
            raise
        return False, None


@contextmanager
def deadline(seconds: float, token: object = None) -> Iterator[None]:
    """Raise ``OutOfTime(seconds, token)`` in the block once ``seconds`` of wall-clock time have passed (SIGALRM,
    so in the main thread only; elsewhere the block runs unbounded). Pure-Python work such as sympy's stops at its
    next bytecode; a single native call (a big-integer product, bounded in size by the estimates) first ends.
    Inside another deadline the inner one ends no later than the outer, which is re-armed with what is left of
    it (at once if nothing is); catch an OutOfTime through :func:`within`, which tells the two apart."""
    if not hasattr(signal, "setitimer") or threading.current_thread() is not threading.main_thread():
        yield
        return
    outer = signal.getitimer(signal.ITIMER_REAL)[0]
    start = time.monotonic()

    def expire(signum: int, frame: object) -> None:
        raise OutOfTime(seconds, token)

    previous = signal.signal(signal.SIGALRM, expire)  # 1e-6 s at least (0 would disarm it), 1e8 at most (time_t)
    signal.setitimer(signal.ITIMER_REAL, min(max(seconds, 1e-6), outer or 1e8, 1e8))
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)
        if outer:  # the outer deadline goes on (at once, if its time is up)
            signal.setitimer(signal.ITIMER_REAL, max(outer - (time.monotonic() - start), 1e-6))
