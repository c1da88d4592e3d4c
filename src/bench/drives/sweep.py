"""Parameter sweeps of drive variants (``bench drives --vary NAME=START:STOP:STEPS``).

At every point of the sweep (one parameter, or a grid of two) each variant whose model depends on a
swept parameter is parsed anew with that parameter set (``load_spec_at``: every expression that uses
it follows), planned along the same task, and its figures computed from the analytic model and from
the MJCF with the spec's ``[[mapping.parameters]]`` set at that point (``bench.engine.mapped_parameters``); the
torques of the two sides are compared at every point. A swept parameter that changes a variant's model
but reaches none of its mapped MJCF attributes is refused, naming it: the MuJoCo side would not follow.
A variant that does not use a swept parameter is computed once.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import sympy

from bench.drives.tasks import Path
from bench.drives.variants import DriveResult, drive
from bench.spec import budgets
from bench.spec.errors import BenchInputError
from bench.spec.robot_spec import RobotSpec, load_spec_at

MAX_PARAMETERS = 2
BALANCED = 1e-9  # coupling index at or below which the balance (decoupling) condition is met


@dataclass(frozen=True)
class Vary:
    """One swept parameter: ``steps`` values from ``start`` to ``stop``."""

    name: str
    start: float
    stop: float
    steps: int

    @property
    def values(self) -> np.ndarray:
        return np.linspace(self.start, self.stop, self.steps)

    @classmethod
    def parse(cls, text: str) -> Vary:
        """``NAME=START:STOP:STEPS``; a malformed one raises ValueError with the reason."""
        name, eq, rest = text.partition("=")
        parts = rest.split(":")
        if not eq or not name.strip() or len(parts) != 3:
            raise ValueError(f"expected NAME=START:STOP:STEPS, got {text!r}")
        try:
            start, stop = float(parts[0]), float(parts[1])
            steps = int(parts[2])
        except ValueError:
            raise ValueError(f"expected numbers in NAME=START:STOP:STEPS (STEPS an integer), got {text!r}") from None
        if not (np.isfinite(start) and np.isfinite(stop)) or steps < 2 or steps > 1001 or start == stop:
            raise ValueError(f"{text!r}: START and STOP finite and different, 2 <= STEPS <= 1001")
        if budgets.over(budgets.MAGNITUDE, max(abs(start), abs(stop))):
            raise ValueError(f"{text!r}: START and STOP within ±{budgets.MAGNITUDE.value:g} ({budgets.MAGNITUDE.what})")
        return cls(name.strip(), start, stop, steps)


def _free(expr: object) -> set[str]:
    return {s.name for s in getattr(expr, "free_symbols", set())} if isinstance(expr, sympy.Basic) else set()


def affected(spec: RobotSpec, name: str) -> set[str]:
    """The parameters whose value changes when ``name`` is set: itself and those defined through it."""
    out = {name}
    for key, expr in spec.parameters.items():  # in definition order: a definition uses earlier ones only
        if key != name and _free(expr) & out:
            out.add(key)
    return out


def model_uses(spec: RobotSpec, names: set[str]) -> list[str]:
    """The places of the model (bodies, DH rows, loops, motors, gravity) whose expressions use any of ``names``."""
    places: list[tuple[str, object]] = [(f"gravity[{i}]", g) for i, g in enumerate(spec.gravity)]
    for i, row in enumerate(spec.dh):
        places += [(f"dh[{i + 1}].{k}", getattr(row, k)) for k in ("a", "alpha", "d", "theta")]
    for chain in spec.chains:
        for i, row in enumerate(chain.dh):
            places += [(f"chains.{chain.name}.dh[{i + 1}].{k}", getattr(row, k)) for k in ("a", "alpha", "d", "theta")]
    for body in spec.bodies:
        places += [(f"bodies.{body.name}.mass", body.mass)] + [(f"bodies.{body.name}.com", c) for c in body.com]
        places += [(f"bodies.{body.name}.inertia", c) for c in body.inertia]
    for loop in spec.loops:
        places += [(f"loops.{loop.name}", c) for c in (*loop.a.point, *loop.b.point)]
    for a in spec.actuators:
        places += [(f"actuators.{a.name}.rotor_inertia", a.rotor_inertia), (f"actuators.{a.name}.torque_limit", a.torque_limit)]
    return list(dict.fromkeys(where for where, expr in places if _free(expr) & names))


def check_sweep(specs: list[RobotSpec], varies: list[Vary]) -> dict[str, list[str]]:
    """Per variant, the swept parameters its model uses; bad input for a parameter that no variant has,
    or one that changes a variant's model without reaching its MJCF."""
    if len(varies) > MAX_PARAMETERS:
        raise BenchInputError("--vary", f"at most {MAX_PARAMETERS} parameters (a grid of two), got {len(varies)}")
    names = [v.name for v in varies]
    if problem := budgets.at_most(budgets.GRID_POINTS, math.prod(v.steps for v in varies), "points"):
        raise BenchInputError("--vary", f"a grid of {' × '.join(str(v.steps) for v in varies)} = {problem}")
    if len(set(names)) != len(names):
        raise BenchInputError("--vary", f"a parameter swept twice: {', '.join(names)}")
    uses: dict[str, list[str]] = {}
    for vary in varies:
        if not any(vary.name in s.parameters for s in specs):
            known = sorted(set().union(*(s.parameters for s in specs)))
            raise BenchInputError("--vary", f"no variant has a parameter {vary.name!r} (parameters: {', '.join(known)})")
    for spec in specs:
        uses[spec.name] = []
        for vary in varies:
            if vary.name not in spec.parameters:
                continue
            changed = affected(spec, vary.name)
            places = model_uses(spec, changed)
            if not places:
                continue
            mapped = [e for e in spec.mapping.parameters if any(_free(v) & changed for v in e.value)]
            if not mapped:
                raise BenchInputError(spec.path, f"--vary {vary.name}: {vary.name} changes {spec.name}'s model "
                                                 f"({', '.join(places[:3])}{' …' if len(places) > 3 else ''}) but no "
                                                 "[[mapping.parameters]] entry carries it to the MJCF")
            uses[spec.name].append(vary.name)
    return uses


def points(varies: list[Vary]) -> list[dict[str, float]]:
    """Every point of the sweep: the grid of the parameters' values, the first varying slowest."""
    return [dict(zip([v.name for v in varies], map(float, combo))) for combo in itertools.product(*(v.values for v in varies))]


Progress = Callable[[str, int, int], None]


def run_sweep(specs: list[RobotSpec], paths: list[Path], varies: list[Vary], payload: float = 0.0,
              samples: int | None = None, progress: Progress | None = None) -> dict[str, object]:
    """Every variant at every point: {"points": [...], "results": {arm: [DriveResult per point]}}."""
    uses = check_sweep(specs, varies)
    grid = points(varies)
    total = sum(len(grid) if uses[s.name] else 1 for s in specs)
    done = 0
    results: dict[str, list[DriveResult]] = {}
    for spec, path in zip(specs, paths):
        if not uses[spec.name]:
            result = drive(spec, path, payload)
            results[spec.name] = [result] * len(grid)
            done += 1
            if progress:
                progress("sweep", done, total)
            continue
        row = []
        for point in grid:
            values = {k: v for k, v in point.items() if k in uses[spec.name]}
            try:
                at = load_spec_at(spec.path, values)
            except BenchInputError as exc:  # r_cw = 0 where m_cw = (…)/r_cw: the point is the bad input
                at_point = ", ".join(f"{k} = {v:g}" for k, v in values.items())
                raise BenchInputError("--vary", f"at {at_point}: {exc}") from None
            row.append(drive(at, path, payload))
            done += 1
            if progress:
                progress("sweep", done, total)
        results[spec.name] = row
    return {"points": grid, "results": results, "uses": uses}


def claim_checks(results: list[DriveResult]) -> list[dict[str, object]]:
    """The assignment's problem-7 claims, each holding or not, for one set of variants at one point.

    The reference is the first direct-drive variant (else the first variant). Direct drive: "strong
    inertial coupling" (coupling index ≥ 0.1). Remote drive: "inertial forces are dealt with" (motor 1's
    peak torque below the reference's). Five-bar: "the joints decouple" (coupling index ≤ 1e-9) and "high
    load-bearing capacity" (its payload within the torque limits above the reference's)."""
    reference = next((r for r in results if r.kind == "direct"), results[0])
    ref = reference.figures
    out: list[dict[str, object]] = []
    for r in results:
        f = r.figures
        if r.kind == "direct":
            out.append({"arm": r.arm, "claim": "strong inertial coupling", "holds": f["coupling_index"] >= 0.1,
                        "because": f"coupling index {f['coupling_index']:.2f} (≥ 0.1)"})
        elif r.kind == "remote":
            out.append({"arm": r.arm, "claim": f"relieves motor 1 (against {reference.arm})",
                        "holds": f["peak_torque"][0] < ref["peak_torque"][0],
                        "because": f"motor 1 peak {f['peak_torque'][0]:.1f} vs {ref['peak_torque'][0]:.1f} N m"})
        else:
            out.append({"arm": r.arm, "claim": "the joints decouple", "holds": f["coupling_index"] <= BALANCED,
                        "because": f"coupling index {f['coupling_index']:.1e} (≤ {BALANCED:g})"})
            out.append({"arm": r.arm, "claim": f"high load-bearing capacity (against {reference.arm})",
                        "holds": f["max_payload"] > ref["max_payload"],
                        "because": f"payload {f['max_payload']:.3f} vs {ref['max_payload']:.3f} kg"})
    return out


def above(x: np.ndarray, a: np.ndarray, b: np.ndarray) -> list[tuple[float, float]]:
    """The intervals of x where curve a lies above curve b (ends interpolated linearly between sweep points)."""
    d = a - b
    cross = lambda k: float(x[k] + (x[k + 1] - x[k]) * (-d[k]) / (d[k + 1] - d[k]))  # noqa: E731
    out, start = [], float(x[0]) if d[0] > 0 else None
    for k in range(len(x) - 1):
        if d[k] <= 0 < d[k + 1]:
            start = cross(k)
        elif d[k] > 0 >= d[k + 1] and start is not None:
            out.append((start, cross(k)))
            start = None
    if start is not None:
        out.append((start, float(x[-1])))
    return out
