"""``bench singularities ARM [--samples N] [--seed S] [--json] [--plot FILE.png]``."""

from __future__ import annotations

import argparse
import math
from typing import TYPE_CHECKING

from bench.cli import terminal
from bench.cli.commands import defaults
from bench.cli.commands.arguments import arm, integer_at_least, output_file, seed
from bench.spec.budgets import HELD_SAMPLES

if TYPE_CHECKING:
    from bench.studies.singularities import SingularityReport

MIN_SAMPLES = 10  # enough states to find some on each family and some away from all


def register(commands: argparse._SubParsersAction) -> None:
    p = commands.add_parser("singularities", help="singular families of det J, checked against MuJoCo",
                            description="State each singular family of an arm (a factor of det J), check the "
                                        "factorization, that MuJoCo's Jacobian loses rank on every family and not "
                                        "away from them, the wrist-centre decoupling (spherical wrists), and show "
                                        "manipulability and condition number along a path through a singularity.")
    p.add_argument("arm", type=arm, metavar="ARM",
                   help="arm name or spec.toml path (its [singularities] table states families, task rows, a path)")
    p.add_argument("--samples", type=integer_at_least(MIN_SAMPLES, HELD_SAMPLES, "samples"), default=defaults.SAMPLES,
                   help=f"random states, at least {MIN_SAMPLES} (default {defaults.SAMPLES})")
    p.add_argument("--seed", type=seed, default=defaults.SEED, help=f"sampling seed (default {defaults.SEED})")
    p.add_argument("--json", action="store_true", help="print a machine-readable report on stdout")
    p.add_argument("--plot", type=output_file("PNG"), metavar="FILE.png", help="write the path plot (PNG) here")
    p.set_defaults(run=run)


def _e(x: float) -> str:
    return "inf" if not math.isfinite(x) else f"{x:.2e}"


def _ok(passed: object) -> str:
    return "[green]pass[/]" if passed else "[bold red]FAIL[/]"


def print_singularities(report: SingularityReport) -> None:
    """Human tables: factorization, decoupling, families, path."""
    from rich.markup import escape

    from bench.studies.singularities import TOL

    out = terminal.stdout
    f = report.factorization
    source = {"spec": "from the spec", "computed": "computed: the rows the arm moves",
              "computed-position": "computed: the position rows the arm moves, as many as its joints"}[report.task_source]
    out.print(f"[bold]{report.arm}[/]: task rows {', '.join(report.task_rows)} ({source}), measure {report.measure}")
    for note in report.notes:
        out.print(f"note: {escape(note)}")
    if report.constant is not None:
        out.print(f"{report.measure} = {report.constant:.10g} · Π conditions below "
                  f"(worst |det J − K Π f| / Hadamard bound: analytic {_e(f['analytic_err'])}, MuJoCo {_e(f['mujoco_err'])}, "
                  f"tol {TOL:.0e}) {_ok(f['passed'])}")
    else:
        at = f", zero at q = {' '.join(f'{v:+.4f}' for v in f['further_zero_at'])}" if f["further_zero_at"] else ""
        smallest = f["min_G_relative"]
        out.print(f"{f['form']}: analytic vs MuJoCo {_e(f['analytic_vs_mujoco_err'])} (tol {TOL:.0e}); smallest of "
                  f"{f['local_minima']} refined minima of G along {f['segments']} random segments "
                  f"{_e(smallest) if smallest is not None else '-'} of its median (a zero on no family if "
                  f"< {f['threshold']:.0e}{at}) {_ok(f['passed'])}")
    if report.decoupling is not None:
        d = report.decoupling
        out.print(f"wrist centre: max |J12| analytic {_e(d['analytic_max_abs_J12'])}, MuJoCo {_e(d['mujoco_max_abs_J12'])}; "
                  f"|det J − det J11 det J22| / Hadamard: analytic {_e(d['analytic_det_identity_err'])}, "
                  f"MuJoCo {_e(d['mujoco_det_identity_err'])}; J analytic vs mj_jacSite {_e(d['jacobian_agreement'])} "
                  f"{_ok(d['passed'])}")
    table = terminal.table("singular families (MuJoCo σ_min of mj_jacSite at states on each family)")
    for column in ("family", "condition on q", "meaning"):
        terminal.text_column(table, column)
    for column in ("states", "max σ_min\nMuJoCo", "max σ_min\nanalytic"):
        terminal.number_column(table, column)
    table.add_column("", no_wrap=True)
    for fam in report.families:
        table.add_row(str(fam["name"]), str(fam["condition"]), str(fam["meaning"]), str(fam["states"]),
                      _e(fam["mujoco_max_sigma_min"]), _e(fam["analytic_max_sigma_min"]), _ok(fam["passed"]))
    a = report.away
    table.add_row("(away from all)", "every |f| ≥ 10 % of its max", "", str(a["states"]),
                  f"min {_e(a['mujoco_min_sigma_min'])}", f"> {a['floor']:.0e}", _ok(a["passed"]))
    terminal.print_table(table)
    path = terminal.table("along the path")
    terminal.number_column(path, "t")
    terminal.text_column(path, "q")
    for column in ("manipulability", "condition number", "σ_min"):
        terminal.number_column(path, column)
    terminal.text_column(path, "on family")
    for row in report.path:
        path.add_row(f"{row['t']:.3f}", " ".join(f"{v:+.3f}" for v in row["q"]), _e(row["manipulability"]),
                     _e(row["condition_number"]), _e(row["sigma_min"]), ", ".join(row["families_near"]))
    terminal.print_table(path)
    verdict = "[green]all checks pass[/]" if report.passed else "[bold red]failing[/]: " + ", ".join(report.failures())
    out.print(f"{report.arm}: {verdict}")


def run(args: argparse.Namespace) -> int:
    with terminal.steps("singularities", ["loading", "analysing", "plotting"][:2 + (args.plot is not None)]) as step:
        step("loading")
        from bench.spec.robot_spec import load_spec
        from bench.studies.singularities import analyse

        spec = load_spec(args.arm)
        step("analysing")
        report = analyse(spec, samples=args.samples, seed=args.seed)
        if args.plot is not None:
            step("plotting")
            from bench.studies.manipulability_plot import plot_path

            plot_path(report.path, f"{spec.name}: along a path through a singularity", args.plot,
                      [row.kind for row in spec.dh])
    if args.plot is not None:
        from bench.outputs import wrote

        terminal.stderr.print(wrote(args.plot), markup=False, highlight=False, soft_wrap=True)
    if args.json:
        terminal.print_json({**report.to_dict(), "plot": str(args.plot) if args.plot else None})
    else:
        print_singularities(report)
    return 0 if report.passed else 1
