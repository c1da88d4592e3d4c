"""Singular configurations of arms of any number of joints, checked against MuJoCo (Spong §4.9).

The Jacobian is taken on the *task rows*: the rows of the tool's geometric
Jacobian J(q) (in DH frame 0: x, y, z, wx, wy, wz) that the task asks for. The
spec's ``[singularities]`` table names them (``task = ["x", "y", "z", "wz"]``
for a SCARA); by default they are the rows the arm can move, found by
computation: the rows of J not identically zero over the sampled states — and,
when those outnumber the joints while the moved position rows alone do not fall
short of them, only the position rows (a positioning arm's task is where its
tool is: x, y for a planar 2R, x, y, z for an RRP arm). With m
task rows and n joints, J_t (m × n) loses rank where the measure μ vanishes:

    m = n:  μ = det J_t                 (six-axis arms; the SCARA's x, y, z, wz)
    m < n:  μ = det(J_t J_tᵀ)           (redundant arms, e.g. 7 joints, 6 rows)
    m > n:  μ = det(J_tᵀ J_t)           (fewer joints than moved rows, e.g. a pendulum)

For m = n the table states det J_t as a constant times a product of
conditions on q, one per singular family (``[[singularities.families]]``):

    det J_t(q) = K · Π_i f_i(q)

The bench checks this factorization over sampled states (the analytic det J
and MuJoCo's det of ``mj_jacSite`` both equal K Π f_i, K fitted by least
squares), so the families are exactly the zero set of det J. det J does not
depend on the reference point of J: moving it by r multiplies J by
[[I, −[r]×], [0, I]], whose determinant is 1.

For m ≠ n, μ is a sum of squares of maximal minors (Cauchy–Binet): a family
that every minor shares enters squared, μ = Π_i f_i² · G(q), and G ≥ 0 vanishes
only on sets of codimension ≥ 2 if the families are complete. The bench checks
that μ agrees on both sides and looks for a further codimension-1 zero of G:
along random segments in q it refines every local minimum of G (golden section)
and fails if one reaches 0 (a zero of det J Jᵀ on no stated family).

Each family is then checked on MuJoCo: at states on it (one coordinate solved
for by Newton's method with the exact symbolic derivative) the smallest
singular value of MuJoCo's Jacobian vanishes (≤ 1e-12), and at sampled states
away from every family it does not.

For a spherical wrist with centre o_c (Spong §4.9.1, assignment problem 1),
the Jacobian of the point o_c is block lower triangular,

    J = [[J11, 0], [J21, J22]],   det J = det J11 · det J22,

because the wrist axes z3, z4, z5 pass through o_c. Both are checked on the
analytic Jacobian and on MuJoCo's ``mj_jacSite`` at a wrist-centre site (six
joints and six task rows only).

A spec without a ``[singularities]`` table (or without families) is still
analysed: the task rows by computation, μ on both sides, σ_min; with no family
stated, μ must be constant (m = n) or have no zero (m ≠ n), else the report
says that the spec states no family where μ vanishes.

Along a path through a singularity the manipulability w = Π σ_i(J_t)
(= sqrt det J_t J_tᵀ, Yoshikawa; Spong eq. 4.105, = |det J_t| for square J_t)
and the condition number σ_max/σ_min show it as w → 0, κ → ∞. Without a
stated path the path runs across the middle half of every joint range.
"""

from __future__ import annotations

import tomllib
from dataclasses import dataclass, field

import mujoco
import numpy as np
import sympy

from bench.analytic.arm import AnalyticArm
from bench.analytic.dh import frame_transforms
from bench.analytic.jacobian import point_jacobian
from bench.engine.mujoco_arm import MujocoArm
from bench.spec import budgets
from bench.spec.errors import BenchInputError
from bench.spec.expressions import clipped, parse_expression
from bench.spec.robot_spec import RobotSpec

TOL = 1e-12  # on-family σ_min, decoupling, factorization (relative to Hadamard's bound)
AWAY_FLOOR = 1e-6  # σ_min at states away from all families must exceed this
AWAY_MARGIN = 0.1  # "away": every |f_i| ≥ this fraction of its largest sampled value
NEWTON_STEPS = 60
TASK_ROWS = ("x", "y", "z", "wx", "wy", "wz")  # rows of the geometric Jacobian, in DH frame 0
MOVED_ROW = 1e-9  # a row is moved if its largest |entry| over the samples exceeds this × max |J|
LINES, LINE_POINTS, GOLDEN_STEPS = 32, 1001, 60  # the search for a zero of det(J Jᵀ) on no family
FURTHER_ZERO = 1e-10  # a refined minimum of G below this fraction of its segment's median is a zero (a true zero refines to ≲ 1e-12)


@dataclass(frozen=True)
class Family:
    """One singular family: the configurations where ``condition`` (a factor of det J) vanishes."""

    name: str
    condition: sympy.Expr
    solve_for: int  # 0-based index of the coordinate Newton's method solves for
    meaning: str
    f: object = field(repr=False)  # numpy function of q (N, n) -> (N,)
    df: object = field(repr=False)  # ∂f/∂q_solve_for, exact


@dataclass(frozen=True)
class SingularitySpec:
    """The ``[singularities]`` table of a spec."""

    families: tuple[Family, ...]
    wrist_frame: int | None  # DH frame whose origin is the wrist centre
    wrist_site: str | None  # MJCF site on the last link at the wrist centre
    path_from: np.ndarray
    path_to: np.ndarray
    steps: int
    task: tuple[int, ...] | None = None  # indices into TASK_ROWS; None: the rows the arm moves (computed)
    stated: bool = True  # False: the spec has no [singularities] table


def load_singularities(spec: RobotSpec) -> SingularitySpec:
    """Parse the spec's ``[singularities]`` table; a bad table is bad input, a missing one states nothing."""
    src = str(spec.path)
    raw = tomllib.loads(spec.path.read_text()).get("singularities")
    if raw is None:
        lo, hi = np.array([row.q_range for row in spec.dh]).T
        start, end = default_path(lo, hi)
        return SingularitySpec((), None, None, start, end, 41, None, stated=False)
    if not isinstance(raw, dict):
        raise BenchInputError(src, "singularities: expected a table (families of det J = 0, task rows and a path)")
    q = sympy.symbols(f"q1:{spec.n + 1}", real=True)
    names = {**spec.symbols, **{str(s): s for s in q}}
    values = {spec.symbols[k]: v for k, v in spec.values.items()}
    families = []
    rows = raw.get("families", [])
    if not isinstance(rows, list) or not all(isinstance(r, dict) for r in rows):
        raise BenchInputError(src, "singularities.families: expected [[singularities.families]] tables")
    for i, row in enumerate(rows):
        where = f"singularities.families[{i + 1}]"
        name, solve = row.get("name"), row.get("solve_for")
        if not isinstance(name, str) or not isinstance(solve, str) or solve not in names or names[solve] not in q:
            raise BenchInputError(src, f"{where}: needs name and solve_for (one of q1..q{spec.n})")
        expr = parse_expression(row.get("condition"), names, src, f"{where}.condition").subs(values)
        k = q.index(names[solve])
        families.append(Family(name, expr, k, str(row.get("meaning", "")),
                               sympy.lambdify([q], expr, "numpy"), sympy.lambdify([q], sympy.diff(expr, q[k]), "numpy")))
    task = raw.get("task")
    if task is not None:
        if (not isinstance(task, list) or not task or not all(isinstance(t, str) and t in TASK_ROWS for t in task)
                or len(set(task)) != len(task)):
            wrong = ([f"{t!r}" for t in task if not (isinstance(t, str) and t in TASK_ROWS)] if isinstance(task, list) else [])
            doubled = sorted({t for t in task if task.count(t) > 1}) if isinstance(task, list) and not wrong else []
            which = (f" ({', '.join(wrong)} {'is' if len(wrong) == 1 else 'are'} none of them)" if wrong else
                     f" ({', '.join(map(repr, doubled))} twice)" if doubled else "")
            raise BenchInputError(src, f"singularities.task: expected distinct rows out of {', '.join(TASK_ROWS)}{which}")
        task = tuple(sorted(TASK_ROWS.index(t) for t in task))
    wrist = raw.get("wrist_centre", {})
    frame, site = wrist.get("frame"), wrist.get("site")
    if wrist and (not isinstance(frame, int) or not 0 < frame <= spec.n or not isinstance(site, str)):
        raise BenchInputError(src, f"singularities.wrist_centre: expected {{ frame = 1..{spec.n}, site = \"...\" }}")
    if wrist and (spec.n != 6 or (task is not None and len(task) != 6)):
        raise BenchInputError(src, "singularities.wrist_centre: the decoupling det J = det J11 det J22 needs 6 joints "
                                   "and 6 task rows")
    path = raw.get("path")
    if path is None:
        lo, hi = np.array([row.q_range for row in spec.dh]).T
        ends, steps = list(default_path(lo, hi)), 41
    else:
        ends = [path.get(k) if isinstance(path, dict) else None for k in ("from", "to")]
        if not all(isinstance(e, list) and len(e) == spec.n for e in ends):
            raise BenchInputError(src, f"singularities.path: expected from and to, lists of {spec.n} joint values")
        ends = [np.array([spec.number(parse_expression(v, spec.symbols, src, "singularities.path"), "singularities.path")
                          for v in e]) for e in ends]
        steps = path.get("steps", 41)
        if isinstance(steps, bool) or not isinstance(steps, int) or steps < 2 or budgets.over(budgets.PATH_STEPS, steps):
            raise BenchInputError(src, f"singularities.path.steps: expected an integer 2..{int(budgets.PATH_STEPS):,}, "
                                       f"got {clipped(repr(steps), 20)} ({budgets.PATH_STEPS.what})")
    return SingularitySpec(tuple(families), frame, site, ends[0], ends[1], steps, task)


def default_path(lo: np.ndarray, hi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Across the middle half of every joint range: from lo + ¼ span to hi − ¼ span."""
    span = hi - lo
    return lo + span / 4, hi - span / 4


def evaluate_family(family: Family, q: np.ndarray) -> np.ndarray:
    """f(q) for a batch (N, n) -> (N,)."""
    return np.broadcast_to(np.asarray(family.f(q.T), dtype=float), (len(q),)).copy()


def states_on(family: Family, q: np.ndarray) -> np.ndarray:
    """Project random states onto the family: Newton on q[solve_for] with the exact ∂f/∂q.

    Returns the states that converged (|f| ≤ 1e-15 × max(1, scale)), shape (M, n).
    """
    q = q.copy()
    k = family.solve_for
    for _ in range(NEWTON_STEPS):
        f = evaluate_family(family, q)
        df = np.broadcast_to(np.asarray(family.df(q.T), dtype=float), f.shape)
        with np.errstate(divide="ignore", invalid="ignore"):
            q[:, k] -= np.where(df != 0, f / df, 0.0)
    f = evaluate_family(family, q)
    return q[np.isfinite(f) & (np.abs(f) <= 1e-15)]


def hadamard(J: np.ndarray) -> np.ndarray:
    """Hadamard's bound Π_j ‖J[:, j]‖ ≥ |det J|: the natural scale of det J, (N,)."""
    return np.prod(np.linalg.norm(J, axis=-2), axis=-1)


class JacobianSources:
    """Analytic and MuJoCo Jacobians of the tool and of the wrist centre, batched over q."""

    def __init__(self, spec: RobotSpec, wrist_site: str | None) -> None:
        self.analytic = AnalyticArm(spec)
        self.mujoco = MujocoArm(spec.mapping)
        self.tool_site = self.mujoco.site_ids[-1]
        self.wrist_site = self.mujoco.site_id(wrist_site) if wrist_site else None

    def analytic_tool(self, q: np.ndarray) -> np.ndarray:
        return self.analytic.jacobians(q)[:, -1]

    def in_base(self, J: np.ndarray) -> np.ndarray:
        """World-frame Jacobians (N, 6, n) expressed in DH frame 0 (rows x, y, z, wx, wy, wz of TASK_ROWS)."""
        R = self.analytic.world_T_base[:3, :3]
        return np.concatenate([R.T @ J[:, :3], R.T @ J[:, 3:]], axis=1)

    def analytic_point(self, q: np.ndarray, frame: int) -> np.ndarray:
        """World-frame Jacobian of the origin of DH frame ``frame``, carried by the last link."""
        table = self.analytic.table
        T = frame_transforms(table, q)
        J = point_jacobian(table, T, table.n, T[:, frame, :3, 3])
        R = self.analytic.world_T_base[:3, :3]
        return np.concatenate([R @ J[:, :3], R @ J[:, 3:]], axis=1)

    def mujoco_site(self, q: np.ndarray, site: int) -> np.ndarray:
        """``mj_jacSite`` (jacp; jacr) in textbook coordinates, (N, 6, n)."""
        arm, m, d = self.mujoco, self.mujoco.model, self.mujoco.data
        out = np.empty((len(q), 6, arm.S.shape[1]))
        jac = np.zeros((6, m.nv))
        for row, qi in enumerate(q):
            arm.set_state(qi, np.zeros_like(qi))
            mujoco.mj_kinematics(m, d)
            mujoco.mj_comPos(m, d)
            mujoco.mj_jacSite(m, d, jac[:3], jac[3:], site)
            out[row] = jac[:, arm.dof_index] @ arm.S
        return out


def sigma_min(J: np.ndarray) -> np.ndarray:
    """Smallest singular value of each Jacobian, (N,)."""
    return np.linalg.svd(J, compute_uv=False)[:, -1]


def decoupling(src: JacobianSources, frame: int, q: np.ndarray) -> dict[str, float]:
    """Worst |J12| and |det J − det J11 det J22| (relative to Hadamard) at the wrist centre."""
    out: dict[str, float] = {}
    for side, J in (("analytic", src.analytic_point(q, frame)), ("mujoco", src.mujoco_site(q, src.wrist_site))):
        product = np.linalg.det(J[:, :3, :3]) * np.linalg.det(J[:, 3:, 3:])
        out[f"{side}_max_abs_J12"] = float(np.abs(J[:, :3, 3:]).max())
        out[f"{side}_det_identity_err"] = float((np.abs(np.linalg.det(J) - product) / hadamard(J)).max())
        out[f"{side}_max_det_J"] = float(np.abs(np.linalg.det(J)).max())
        out.setdefault("jacobian_agreement", 0.0)
        if side == "mujoco":
            out["jacobian_agreement"] = float(np.abs(J - src.analytic_point(q, frame)).max())
    out["passed"] = all(v <= TOL for k, v in out.items() if not k.endswith("max_det_J"))
    return out


@dataclass
class SingularityReport:
    """Everything ``bench singularities`` shows for one arm."""

    arm: str
    samples: int
    constant: float | None  # K in det J_t = K Π f_i (square task Jacobians only)
    factorization: dict[str, object]
    decoupling: dict[str, float] | None
    families: list[dict[str, object]]
    away: dict[str, float]
    path: list[dict[str, object]]
    task_rows: tuple[str, ...] = TASK_ROWS
    task_source: str = "spec"  # "spec": the table's task key; "computed": the rows the arm moves; "computed-position":
    # the position rows it moves (they alone are as many as its joints)
    measure: str = "det J"
    notes: list[str] = field(default_factory=list)

    @property
    def passed(self) -> bool:
        parts = [self.factorization["passed"], self.away["passed"], *(f["passed"] for f in self.families)]
        return all(parts) and (self.decoupling is None or bool(self.decoupling["passed"]))

    def failures(self) -> list[str]:
        names = [f"family {f['name']}" for f in self.families if not f["passed"]]
        names += [n for n, part in (("factorization", self.factorization), ("away", self.away),
                                    ("decoupling", self.decoupling or {"passed": True})) if not part["passed"]]
        return names

    def to_dict(self) -> dict[str, object]:
        return {"arm": self.arm, "passed": self.passed, "samples": self.samples, "task_rows": list(self.task_rows),
                "task_rows_source": self.task_source, "measure": self.measure, "det_constant": self.constant,
                "factorization": self.factorization, "decoupling": self.decoupling, "families": self.families,
                "away": self.away, "path": self.path, "notes": self.notes}


def product_of_conditions(families: tuple[Family, ...], q: np.ndarray) -> np.ndarray:
    return np.prod([evaluate_family(f, q) for f in families], axis=0) if families else np.ones(len(q))


class TaskMeasure:
    """The task rows of J and the rank measure μ on them (module docstring), batched."""

    def __init__(self, src: JacobianSources, rows: tuple[int, ...], n: int) -> None:
        self.src, self.rows, self.n = src, rows, n
        self.m = len(rows)
        self.name = "det J" if self.m == n else ("det(J Jᵀ)" if self.m < n else "det(Jᵀ J)")

    def analytic(self, q: np.ndarray) -> np.ndarray:
        return self.src.in_base(self.src.analytic_tool(q))[:, self.rows]

    def mujoco(self, q: np.ndarray) -> np.ndarray:
        return self.src.in_base(self.src.mujoco_site(q, self.src.tool_site))[:, self.rows]

    def measure(self, J: np.ndarray) -> np.ndarray:
        """μ, (N,)."""
        if self.m == self.n:
            return np.linalg.det(J)
        return np.linalg.det(J @ np.swapaxes(J, -1, -2) if self.m < self.n else np.swapaxes(J, -1, -2) @ J)

    def scale(self, J: np.ndarray) -> np.ndarray:
        """Hadamard's bound on |μ|: Π column norms (square), Π row norms² (m < n), Π column norms² (m > n)."""
        if self.m == self.n:
            return hadamard(J)
        return np.prod(np.sum(J * J, axis=-1 if self.m < self.n else -2), axis=-1)


def task_rows(src: JacobianSources, stated: tuple[int, ...] | None, q: np.ndarray, where: str) -> tuple[tuple[int, ...], str]:
    """The spec's task rows, or the rows of J (frame 0) that are not identically zero over the samples."""
    if stated is not None:
        return stated, "spec"
    J = src.in_base(src.analytic_tool(q))
    peak = np.abs(J).max(axis=(0, 2))
    rows = tuple(int(i) for i in np.flatnonzero(peak > MOVED_ROW * peak.max()))
    position = tuple(r for r in rows if r < 3)
    source = "computed"
    if len(rows) > J.shape[-1] and len(position) >= J.shape[-1]:
        rows, source = position, "computed-position"  # a positioning arm (a planar 2R, an RRP): where the tool is
    rank = int(np.linalg.matrix_rank(J[:, rows]).max())
    if rank < min(len(rows), J.shape[-1]):
        raise BenchInputError(where, f"singularities: the rows the arm moves ({', '.join(TASK_ROWS[r] for r in rows)}) have rank "
                                     f"{rank} at every sampled state; state the task rows (singularities.task)")
    return rows, source


def analyse(spec: RobotSpec, samples: int = 1000, seed: int = 0) -> SingularityReport:
    """Run every singularity check of the module docstring for one arm."""
    sing = load_singularities(spec)
    src = JacobianSources(spec, sing.wrist_site)
    rng = np.random.default_rng(seed)
    lo, hi = np.array([row.q_range for row in spec.dh]).T
    q = rng.uniform(lo, hi, size=(samples, spec.n))
    rows, source = task_rows(src, sing.task, q, str(spec.path))
    tm = TaskMeasure(src, rows, spec.n)
    notes = [] if sing.stated else ["the spec has no [singularities] table: no family stated, task rows computed"]
    if sing.stated and not sing.families:
        notes.append("the [singularities] table states no family")
    P = product_of_conditions(sing.families, q)
    J_an, J_mj = tm.analytic(q), tm.mujoco(q)
    mu_an, mu_mj = tm.measure(J_an), tm.measure(J_mj)
    if tm.m == tm.n:  # det J_t = K Π f_i, on both sides
        K = float(mu_an @ P / (P @ P))
        factorization: dict[str, object] = {
            "form": "det J = K Π f" if sing.families else "det J = K (no family stated: constant)",
            "analytic_err": float((np.abs(mu_an - K * P) / tm.scale(J_an)).max()),
            "mujoco_err": float((np.abs(mu_mj - K * P) / tm.scale(J_mj)).max())}
        factorization["passed"] = max(factorization["analytic_err"], factorization["mujoco_err"]) <= TOL and K != 0
        constant: float | None = K
    else:
        factorization = further_zeros(tm, sing, spec, lo, hi, rng)
        factorization["analytic_vs_mujoco_err"] = float((np.abs(mu_an - mu_mj) / tm.scale(J_mj)).max())
        factorization["passed"] = bool(factorization["passed"] and factorization["analytic_vs_mujoco_err"] <= TOL)
        constant = None
    if not factorization["passed"] and not sing.families:
        notes.append(f"{tm.name} vanishes or varies, but the spec states no singular family: add "
                     "[[singularities.families]]")
    families = []
    for family in sing.families:
        on = states_on(family, q[: max(samples // 5, 20)])
        if len(on) == 0:
            raise BenchInputError(spec.path, f"singularities: no state found on family {family.name!r} "
                                             f"(Newton on q{family.solve_for + 1} did not converge)")
        s_mj = sigma_min(tm.mujoco(on))
        s_an = sigma_min(tm.analytic(on))
        families.append({"name": family.name, "condition": f"{family.condition} = 0", "solve_for": f"q{family.solve_for + 1}",
                         "meaning": family.meaning, "states": len(on), "mujoco_max_sigma_min": float(s_mj.max()),
                         "analytic_max_sigma_min": float(s_an.max()), "passed": bool(max(s_mj.max(), s_an.max()) <= TOL)})
    if sing.families:
        values = np.abs([evaluate_family(f, q) for f in sing.families])
        away_rows = np.all(values >= AWAY_MARGIN * values.max(axis=1, keepdims=True), axis=0)
    else:
        away_rows = np.ones(len(q), dtype=bool)
    s_away = sigma_min(J_mj[away_rows])
    away = {"states": int(away_rows.sum()), "mujoco_min_sigma_min": float(s_away.min()) if len(s_away) else float("nan"),
            "floor": AWAY_FLOOR, "passed": bool(len(s_away) > 0 and s_away.min() > AWAY_FLOOR)}
    decoupled = decoupling(src, sing.wrist_frame, q) if sing.wrist_frame else None
    return SingularityReport(spec.name, samples, constant, factorization, decoupled, families, away,
                             along_path(tm, sing), tuple(TASK_ROWS[r] for r in rows), source, tm.name, notes)


def further_zeros(tm: TaskMeasure, sing: SingularitySpec, spec: RobotSpec, lo: np.ndarray, hi: np.ndarray,
                  rng: np.random.Generator) -> dict[str, object]:
    """μ = Π f_i² · G (m ≠ n): look for a zero of G, i.e. of μ on no stated family, along random segments.

    Every interior local minimum of G along LINES random segments (LINE_POINTS points each, away from the
    stated families) is refined by golden section; a refined minimum below FURTHER_ZERO × the segment's
    median G is a zero of μ that no family explains.
    """
    ends = rng.uniform(lo, hi, size=(2, LINES, spec.n))

    def states(line: np.ndarray, t: np.ndarray) -> np.ndarray:
        return ends[0, line] + t[:, None] * (ends[1, line] - ends[0, line])

    def G(line: np.ndarray, t: np.ndarray) -> np.ndarray:
        qs = states(line, t)
        J = tm.analytic(qs)
        return tm.measure(J) / tm.scale(J) / product_of_conditions(sing.families, qs) ** 2

    t = np.linspace(0.0, 1.0, LINE_POINTS)
    line_of = np.repeat(np.arange(LINES), LINE_POINTS)
    t_all = np.tile(t, LINES)
    qs = states(line_of, t_all)
    with np.errstate(divide="ignore", invalid="ignore"):
        values = G(line_of, t_all).reshape(LINES, LINE_POINTS)
    f = np.abs([evaluate_family(fam, qs) for fam in sing.families]).reshape(len(sing.families), LINES, LINE_POINTS)
    ok = np.all(f >= 1e-2 * f.max(axis=(1, 2), keepdims=True), axis=0) if sing.families else np.ones_like(values, bool)
    with np.errstate(invalid="ignore"):
        median = np.nanmedian(np.where(ok, values, np.nan), axis=1)  # a segment may lie near a family throughout
    inner = (values[:, 1:-1] < values[:, :-2]) & (values[:, 1:-1] <= values[:, 2:]) & ok[:, :-2] & ok[:, 1:-1] & ok[:, 2:]
    line, k = np.nonzero(inner)
    a, b = t[k], t[k + 2]
    ratio = (np.sqrt(5) - 1) / 2
    for _ in range(GOLDEN_STEPS):  # golden section on every bracket at once
        c, d = b - ratio * (b - a), a + ratio * (b - a)
        left = G(line, c) < G(line, d)
        a, b = np.where(left, a, c), np.where(left, d, b)
    refined = G(line, (a + b) / 2) / median[line] if len(line) else np.array([np.inf])
    refined = np.where(np.isfinite(refined), refined, -np.inf)  # a non-finite G is reported, never passed over
    worst = int(np.argmin(refined)) if len(line) else None
    found = bool(len(line) and refined[worst] < FURTHER_ZERO)
    out: dict[str, object] = {
        "form": f"{tm.name} = Π f² · G" if sing.families else f"{tm.name} = G (no family stated)",
        "segments": LINES, "local_minima": int(len(line)),
        "min_G_relative": float(refined.min()) if len(line) else None,
        "min_G_sampled_relative": float(np.nanmin(np.where(ok, values, np.nan) / median[:, None])),
        "further_zero_at": states(line[worst:worst + 1], ((a + b) / 2)[worst:worst + 1])[0].tolist() if found else None,
        "threshold": FURTHER_ZERO}
    out["passed"] = not found
    return out


def along_path(tm: TaskMeasure, sing: SingularitySpec) -> list[dict[str, object]]:
    """Manipulability and condition number (MuJoCo and analytic) along the spec's straight path in q."""
    t = np.linspace(0.0, 1.0, sing.steps)
    q = sing.path_from + t[:, None] * (sing.path_to - sing.path_from)
    J_mj, J_an = tm.mujoco(q), tm.analytic(q)
    s = np.linalg.svd(J_mj, compute_uv=False)
    w_an = np.prod(np.linalg.svd(J_an, compute_uv=False), axis=1)  # = sqrt(det J Jᵀ), without squaring round-off
    with np.errstate(divide="ignore"):
        kappa = np.where(s[:, -1] > 0, s[:, 0] / s[:, -1], np.inf)
    return [{"t": float(t[i]), "q": q[i].tolist(), "manipulability": float(np.prod(s[i])),
             "manipulability_analytic": float(w_an[i]), "condition_number": float(kappa[i]),
             "sigma_min": float(s[i, -1]),
             "families_near": [f.name for f in sing.families if abs(float(evaluate_family(f, q[i:i + 1])[0])) < 1e-9]}
            for i in range(len(t))]
