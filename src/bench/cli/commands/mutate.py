"""``bench mutate [ARM...] [--samples N] [--seed S] [--only NAME...] [--json] [--list]``."""

from __future__ import annotations

import argparse
import math
from typing import TYPE_CHECKING

from bench.cli import terminal
from bench.cli.commands import defaults
from bench.cli.commands.arguments import arm, held_samples, seed, shipped_arms

if TYPE_CHECKING:
    from bench.mutation.run import MutationReport


def register(commands: argparse._SubParsersAction) -> None:
    p = commands.add_parser("mutate", help="apply realistic modelling mistakes to copies of each arm; each must be caught",
                            description="Apply every mistake of the mutation catalogue to a temporary copy of each arm "
                                        "(its spec, its MJCF or the analytic formulas) and validate the copy. Exit 0 if "
                                        "every mutation is detected with the right quantity failing first, or changes no "
                                        "compared quantity (computed, not argued) and is not detected; 1 otherwise.")
    p.add_argument("arms", nargs="*", type=arm, metavar="ARM", help="arm names or spec.toml paths; default: every arm")
    p.add_argument("--samples", type=held_samples, default=defaults.MUTATION_SAMPLES,
                   help=f"random states per mutated arm (default {defaults.MUTATION_SAMPLES})")
    p.add_argument("--seed", type=seed, default=defaults.SEED, help=f"sampling seed (default {defaults.SEED})")
    p.add_argument("--only", nargs="+", metavar="NAME", help="run only these mutations")
    p.add_argument("--json", action="store_true", help="print a machine-readable report on stdout")
    p.add_argument("--list", action="store_true", help="list the catalogue and exit")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from bench.mutation.catalogue import CATALOGUE
    from bench.mutation.run import mutate, select

    if args.list:
        for m in CATALOGUE:
            terminal.stdout.print(f"{m.name:38} {m.side:8} {m.expect or 'any':17} {m.mistake}", markup=False)
        return 0
    chosen = select(args.only)
    with terminal.progress_bar("mutating") as progress:
        report = mutate(args.arms or shipped_arms(), chosen, samples=args.samples, seed=args.seed, progress=progress)
    if args.json:
        terminal.print_json(report.to_dict())
    else:
        print_table(report)
    return 0 if report.passed else 1


def _error(value: float) -> str:
    return "inf" if not math.isfinite(value) else f"{value:.1e}"


def print_table(report: MutationReport) -> None:
    """The detection table: one row per mutation and arm."""
    from rich.markup import escape

    table = terminal.table("mutation detection")
    for column in ("arm", "mutation", "side", "detected", "first failing", "worst error", "verdict", "target / why undetectable"):
        if column == "worst error":
            terminal.number_column(table, column)
        else:
            table.add_column(column, justify="left", no_wrap=column != "target / why undetectable", overflow="fold")
    for o in report.outcomes:
        if o.refused:  # refused as bad input by the check the catalogue names: caught before any comparison
            verdict, note = "[green]caught[/] (refused)", o.error
        elif o.error:
            verdict, note = "[bold red]ERROR[/]", o.error
        elif o.undetectable_reason:
            verdict, note = ("[yellow]undetectable[/]" if o.caught else "[bold red]DETECTED, YET UNCHANGED[/]"), o.undetectable_reason
        else:
            verdict = "[green]caught[/]" if o.caught else (
                "[bold red]MISSED[/]" if not o.detected else f"[bold red]WRONG QUANTITY[/] (expected {o.mutation.expect})")
            note = o.target
        table.add_row(o.arm, o.mutation.name, o.mutation.side, "yes" if o.detected else "no",
                      o.first_failing_quantity or "—", _error(o.worst_error), verdict, escape(note))
    terminal.print_table(table)
    counts = report.summary()
    failed = [f"{o.arm}: {o.mutation.name}" for o in report.outcomes if not o.caught]
    failed += [f"{c.name}: control fails {', '.join(c.failures())}" for c in report.controls if not c.passed]
    arms = len(report.controls)
    summary = (f"{terminal.plural(len(report.outcomes), 'mutation')} on {terminal.plural(arms, 'arm')} "
               f"({terminal.plural(report.samples, 'random state')} each, seed {report.seed}): "
               f"{counts['detected']} detected, {counts['undetectable']} undetectable (computed: no compared quantity changes), "
               f"{counts['not_applicable']} not applicable, {counts['missed']} missed; ")
    verdict = "[green]every detectable mutation caught, controls pass[/]" if report.passed else f"[bold red]{terminal.plural(len(failed), 'failure')}[/]: " + escape("; ".join(failed))
    terminal.stdout.print(summary + verdict)
