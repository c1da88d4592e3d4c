"""``bench inspect FILE.rrd [--json] [--open]``: read a recording back without a viewer."""

from __future__ import annotations

import argparse
import math
import os
import shutil
import subprocess
import sys
from pathlib import Path
from typing import TYPE_CHECKING

from bench.cli import terminal

if TYPE_CHECKING:
    from bench.recording.inspection import Inspection


def register(commands: argparse._SubParsersAction) -> None:
    p = commands.add_parser("inspect", help="summarize a bench recording (.rrd) and its verdict",
                            description="Read a recording written by bench record / bench validate --record: arm, "
                                        "trajectory, time range, entities, and per check the worst error in the file "
                                        "and the verdict. Exit 0 if it records no failure, 1 if it does, 2 if the file "
                                        "is not a bench recording or is damaged.")
    p.add_argument("file", type=Path, metavar="FILE.rrd")
    p.add_argument("--json", action="store_true", help="print a machine-readable summary on stdout")
    p.add_argument("--open", action="store_true", help="also open the file in the Rerun viewer (needs a display)")
    p.set_defaults(run=run)


def open_viewer(path: Path) -> None:
    """Start the Rerun viewer on ``path`` in the background, if there is a display to show it on."""
    if not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY") or sys.platform in ("darwin", "win32")):
        terminal.stderr.print("bench: no display (DISPLAY/WAYLAND_DISPLAY unset): not starting the viewer", markup=False)
        return
    viewer = shutil.which("rerun", path=str(Path(sys.executable).parent)) or shutil.which("rerun")
    if viewer is None:
        terminal.stderr.print("bench: the rerun viewer is not installed: not starting it", markup=False)
        return
    subprocess.Popen([viewer, str(path)], start_new_session=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def _err(value: float) -> str:
    return "inf" if not math.isfinite(value) else f"{value:.2e}"


def print_inspection(inspection: Inspection) -> None:
    """What the file holds, then one table per timeline: check, n, worst errors, tolerance, verdict."""
    from bench.recording.recorder import TIMELINES

    meta, options, data = inspection.meta, inspection.meta["options"], terminal.data  # every text from the file: data()
    out = terminal.stdout
    out.print(f"[bold]{data(inspection.path)}[/]: {data(meta['arm'])} — {data(meta['title'])}", markup=True, highlight=False)
    out.print(f"recording id {data(meta['recording_id'])} (content {data(meta['content_sha256'][:12])}…); "
              f"seal and digests verified", highlight=False)
    out.print(f"trajectory {data(repr(options['trajectory']))}: {options['duration']:g} s at {options['rate']:g} Hz; "
              f"validation: {options['samples']} random states (seed {options['seed']}) plus special states")
    for timeline, (first, last) in inspection.ranges.items():
        unit = " s" if timeline == "time" else ""
        out.print(f"timeline {data(repr(timeline))}: {first:g} … {last:g}{unit}")
    groups = sorted({"/".join(e.split("/")[:2]) for e in inspection.entities if e})
    out.print(f"{len(inspection.entities)} entities under " + data(", ".join(groups)), soft_wrap=True)
    for timeline, checks in inspection.checks.items():
        table = terminal.table(f"timeline {data(repr(timeline))}: {data(TIMELINES.get(timeline, timeline))}")
        table.add_column("check", overflow="fold")
        for column in ("n", "max abs err", "max rel err", "tol"):
            terminal.number_column(table, column)
        table.add_column("worst at", overflow="fold")
        table.add_column("", no_wrap=True)
        for c in checks:
            table.add_row(data(c.name), str(c.n), _err(c.max_abs_err), _err(c.max_rel_err), f"{c.tol:.0e} {c.kind}",
                          data(c.worst_at()), "[green]pass[/]" if c.passed else "[bold red]FAIL[/]")
        terminal.print_table(table)
    failures = inspection.failures()
    out.print("[green]the recording records no failure[/]" if not failures else
              f"[bold red]the recording records {terminal.plural(len(failures), 'failing check')}[/]: "
              + data(", ".join(failures)))


def run(args: argparse.Namespace) -> int:
    from bench.recording.inspection import inspect_recording

    inspection = inspect_recording(args.file)
    if args.json:
        terminal.print_json(inspection.to_dict())
    else:
        print_inspection(inspection)
    if args.open:
        open_viewer(args.file)
    return 0 if inspection.passed else 1
