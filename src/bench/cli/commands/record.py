"""``bench record ARM [--trajectory NAME] [--duration S] [--rate HZ] [--samples N] [--seed S] [-o FILE.rrd]``."""

from __future__ import annotations

import argparse
from pathlib import Path

from bench.cli import terminal
from bench.cli.commands import defaults
from bench.cli.commands.arguments import arm, held_samples, output_file, seed
from bench.cli.commands.recording_options import add_recording_options, options_from
from bench.spec.errors import BenchInputError


def register(commands: argparse._SubParsersAction) -> None:
    p = commands.add_parser("record", help="write a Rerun recording of one arm's validation and a trajectory",
                            description="Validate one arm (as bench validate does) and record the sampled states, a "
                                        "smooth trajectory, the robot in 3D and every error to a Rerun .rrd file; "
                                        "exit 0 if every check passes, 1 if one fails.")
    p.add_argument("arm", type=arm, metavar="ARM", help="arm name (see bench validate --list) or spec.toml path")
    add_recording_options(p)
    p.add_argument("--samples", type=held_samples, default=defaults.SAMPLES,
                   help=f"random validation states (default {defaults.SAMPLES})")
    p.add_argument("--seed", type=seed, default=defaults.SEED, help=f"sampling seed (default {defaults.SEED})")
    p.add_argument("-o", "--output", type=rrd_file, metavar="FILE.rrd", help="output file (default ARM.rrd)")
    p.set_defaults(run=run)


def rrd_file(text: str) -> Path:
    """A writable ``.rrd`` path (another extension is bad input: the viewer opens .rrd files by name)."""
    path = output_file(".rrd")(text)
    if path.suffix.lower() != ".rrd":
        raise BenchInputError(path, f"a recording is written as FILE.rrd, not {path.suffix or 'a name without extension'}")
    return path


def run(args: argparse.Namespace) -> int:
    from bench.outputs import wrote
    from bench.recording.recorder import record_spec
    from bench.spec.robot_spec import load_spec

    spec = load_spec(args.arm)
    options = options_from(args)  # checked before any work
    output = args.output or Path(f"{spec.name}.rrd")
    with terminal.progress_bar("recording") as progress:
        report = record_spec(spec, output, options, progress)
    failures = report.failures()
    status = "all checks pass" if report.passed else (
        f"{terminal.plural(len(failures), 'check')} {terminal.verb(len(failures), 'fails', 'fail')}: {', '.join(failures)}")
    terminal.stderr.print(f"{wrote(output)}: {spec.name}, {status}", markup=False, highlight=False, soft_wrap=True)
    return 0 if report.passed else 1
