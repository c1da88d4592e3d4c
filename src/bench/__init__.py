"""bench: a MuJoCo-validated testbench for the analytic kinematics and dynamics of manipulators.

The public API (what docs/how-to/python-api.md uses)::

    import bench
    report = bench.validate("elbow_direct", samples=1000, seed=0)
    report.passed, report.failures(), report.robots[0].check("inertia").max_rel_err
    spec = bench.load_spec("ur5")          # a shipped arm's name or a spec's path
    arm = bench.AnalyticArm(spec)          # the analytic side: arm.inertia(q), arm.bias(q, qd), ...
    spec, results = bench.derive("elbow_direct", ("D", "phi"))      # what `bench derive` prints
    results, provenance = bench.check("examples/assignment-3-claims.toml")  # `bench check`
    report = bench.mutate(["cartesian"])                              # `bench mutate`

Names are imported on first use, so ``import bench`` (and ``bench --help``) stays fast.
The package's parts, one subpackage each (each one's docstring says what it may import):
``spec`` (the input), ``analytic`` and ``engine`` (the two independent sides), ``validation``
(the comparison), and the tools on top: ``symbolic``, ``studies``, ``drives``, ``recording``,
``mutation``, ``cli``; ``outputs`` writes output files atomically.
"""

from __future__ import annotations

TYPE_CHECKING = False  # not typing's: the console script imports this package first, and start-up must stay short
__version__ = "0.1.0"

_EXPORTS = {
    "validate": "bench.validation.validate", "Report": "bench.validation.validate",
    "RobotReport": "bench.validation.validate", "Check": "bench.validation.compare",
    "load_spec": "bench.spec.robot_spec", "RobotSpec": "bench.spec.robot_spec",
    "BenchInputError": "bench.spec.errors", "AnalyticArm": "bench.analytic.arm",
    "derive": "bench.symbolic.derive", "check": "bench.symbolic.claims", "mutate": "bench.mutation.run",
    "audit": "bench.studies.audit",
}
__all__ = ["AnalyticArm", "audit", "BenchInputError", "Check", "Report", "RobotReport", "RobotSpec", "__version__", "check",
           "derive", "load_spec", "mutate", "validate"]

if TYPE_CHECKING:
    from bench.analytic.arm import AnalyticArm
    from bench.mutation.run import mutate
    from bench.spec.errors import BenchInputError
    from bench.spec.robot_spec import RobotSpec, load_spec
    from bench.studies.audit import audit
    from bench.symbolic.claims import check
    from bench.symbolic.derive import derive
    from bench.validation.compare import Check
    from bench.validation.validate import Report, RobotReport, validate


def __getattr__(name: str) -> object:
    if name in _EXPORTS:
        import importlib

        return getattr(importlib.import_module(_EXPORTS[name]), name)
    raise AttributeError(f"module 'bench' has no attribute {name!r}")
