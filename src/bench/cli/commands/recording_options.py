"""Options shared by ``bench record`` and ``bench validate --record``: the trajectory to record."""

from __future__ import annotations

import argparse
import math
from typing import TYPE_CHECKING

from bench.cli.commands import defaults
from bench.cli.commands.arguments import positive_number
from bench.spec import budgets
from bench.spec.errors import BenchInputError

if TYPE_CHECKING:
    from bench.recording.recorder import RecordOptions


DEFAULTS = {"trajectory": defaults.TRAJECTORY, "duration": defaults.DURATION, "rate": defaults.RATE}


def add_recording_options(p: argparse.ArgumentParser) -> None:
    """--trajectory, --duration, --rate."""
    p.add_argument("--trajectory", choices=sorted(defaults.TRAJECTORIES), default=defaults.TRAJECTORY,
                   help=f"smooth joint trajectory recorded on the 'time' timeline (default {defaults.TRAJECTORY})")
    p.add_argument("--duration", type=positive_number, default=defaults.DURATION,
                   help=f"trajectory duration in s (default {defaults.DURATION:g})")
    p.add_argument("--rate", type=positive_number, default=defaults.RATE,
                   help=f"trajectory sampling rate in Hz (default {defaults.RATE:g})")


def options_from(args: argparse.Namespace) -> RecordOptions:
    """The recording options a parsed command line asks for (needs --samples and --seed too)."""
    from bench.recording.recorder import RecordOptions  # noqa: PLC0415 (rerun is imported only when recording)

    points = args.duration * args.rate
    if problem := budgets.at_most(budgets.TRAJECTORY_POINTS, math.ceil(points), "trajectory points"):
        raise BenchInputError("--duration", f"{args.duration:g} s × --rate {args.rate:g} Hz: {problem}")

    return RecordOptions(trajectory=args.trajectory, duration=args.duration, rate=args.rate,
                         samples=args.samples, seed=args.seed)
