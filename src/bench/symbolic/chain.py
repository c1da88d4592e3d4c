"""Symbolic kinematics and dynamics of a DH chain, in the textbook's notation.

From the spec's sympy expressions (DH entries and inertials in the parameter
symbols) this derives, exactly:

* T_i_j = A_{i+1} ⋯ A_j (Spong eqs. 3.8, 3.10), or for a modified table the product of
  Craig's ^{k−1}_k T = Rot_x(α_{k−1}) Trans_x(a_{k−1}) Rot_z(θ_k) Trans_z(d_k) (Craig eq. 3.6).
  Runs of consecutive revolute joints with parallel axes (α = 0 between them) are multiplied
  out in closed form, Rot_z(θ_s) Tx(a_s) ⋯ Rot_z(θ_e) = Trans(Σ a_m C_{s..m}, Σ a_m S_{s..m}) Rot_z(θ_s + ⋯ + θ_e)
  (in Craig's order the run starts with its row's Rot_x Trans_x and the a's of the later rows
  lag one joint behind), so T comes out as the textbook writes it, with C_23 = cos(q2 + q3);
* the geometric Jacobian of each frame origin (Spong eqs. 4.64, 4.65; joint j about z_j
  through o_j in Craig's frames);
* D(q) = Σ_b m_b J_vb^T J_vb + J_ωb^T R_b I_b R_b^T J_ωb   (Spong eq. 7.45), computed by composite
  rigid bodies in local frames (:mod:`bench.symbolic.composite`, Featherstone's CRBA), per serial chain;
* c_ijk = ½ (∂d_kj/∂q_i + ∂d_ki/∂q_j − ∂d_ij/∂q_k), ∂D/∂q symbolic (Spong eq. 7.52);
* P = −Σ_b m_b g^T r_cb and φ_k = ∂P/∂q_k                    (Spong eq. 7.55);
* τ_k = Σ_j d_kj q̈_j + Σ_ij c_ijk q̇_i q̇_j + φ_k                 (Spong eq. 7.57).

The dynamics are computed in the harmonic ring (:mod:`bench.symbolic.harmonic`), where
simplification is exact and canonical, and printed in product-to-sum form.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import cached_property

import sympy
from sympy.polys.rings import PolyElement

from bench.spec.errors import BenchInputError
from bench.spec.robot_spec import Body, DHRow, RobotSpec
from bench.symbolic import composite
from bench.symbolic.harmonic import HarmonicRing, NotTrigPolynomial, decimals

Vector = list[PolyElement]
VANISHING_BUDGET = 2_000  # operations in one coefficient written out in base parameters (see SymbolicArm.vanishes)


def joint_symbols(n: int, prefix: str = "q") -> tuple[sympy.Symbol, ...]:
    """q1 … qn (or qd1 …, qdd1 …) as real sympy symbols."""
    return tuple(sympy.Symbol(f"{prefix}{i + 1}", real=True) for i in range(n))


@dataclass(frozen=True)
class Rotor:
    """A base-mounted rotor of inertia J driving through the row ``drives`` t: it adds J t tᵀ to D."""

    drives: tuple[float, ...]
    inertia: sympy.Expr


@dataclass(frozen=True)
class Chain:
    """What the symbolic engine reads: DH tables, inertials, gravity, rotors and the parameter symbols.

    ``rows`` is the main serial chain (its rows give the generalized coordinates q, one each);
    ``branches`` are further serial chains from frame 0 driven by the same q (closed chains, whose
    loops close by construction of the coordinates). A row turns with θ_r = C_r · q (its
    ``coefficients``; e_r when empty). ``definitions`` resolves parameters used in angles (α, θ
    offsets) to constants.
    """

    source: str
    rows: tuple[DHRow, ...]
    bodies: tuple[Body, ...]
    gravity: tuple[sympy.Expr, sympy.Expr, sympy.Expr]
    parameters: tuple[sympy.Symbol, ...]
    definitions: dict[sympy.Symbol, sympy.Expr]
    convention: str = "standard"  # "modified": the rows are Craig's (α_{i−1}, a_{i−1}, θ_i, d_i)
    branches: tuple[tuple[DHRow, ...], ...] = ()
    rotors: tuple[Rotor, ...] = ()

    @property
    def n(self) -> int:
        return len(self.rows)

    @property
    def modified(self) -> bool:
        return self.convention == "modified"

    @classmethod
    def from_spec(cls, spec: RobotSpec) -> Chain:
        rotors = tuple(Rotor(a.drives, a.rotor_inertia) for a in spec.actuators if a.rotor_inertia != 0)
        return cls(str(spec.path), spec.dh, spec.bodies, spec.gravity,
                   tuple(spec.symbols[k] for k in spec.parameters),
                   {spec.symbols[k]: v for k, v in spec.parameters.items()}, spec.convention,
                   tuple(c.dh for c in spec.chains), rotors)


def pythagoras(expr: sympy.Expr) -> sympy.Expr:
    """The shortest of expr and expr with S² → 1 − C² or C² → 1 − S² (exact), expanded."""
    candidates = [expr]
    for f, g in ((sympy.sin, sympy.cos), (sympy.cos, sympy.sin)):
        def square(e: sympy.Expr, f: type = f) -> bool:
            return e.is_Pow and isinstance(e.base, f) and e.exp.is_Integer and e.exp >= 2
        def rewrite(e: sympy.Expr, g: type = g) -> sympy.Expr:
            return (1 - g(e.base.args[0]) ** 2) ** (e.exp // 2) * e.base ** (e.exp % 2)
        candidates.append(sympy.expand(expr.replace(square, rewrite)))
    return min(candidates, key=sympy.count_ops)


def tidy(expr: sympy.Expr) -> sympy.Expr:
    """A product-form kinematic entry for print: squares reduced, decimals restored."""
    return decimals(pythagoras(sympy.expand(expr)))


def cross(u: list, v: list) -> list:
    """u × v for 3-vectors of ring elements or sympy expressions."""
    return [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]


def dot(u: list, v: list) -> object:
    return u[0] * v[0] + u[1] * v[1] + u[2] * v[2]


def exact(value: float) -> sympy.Rational:
    """A spec number (a coupling coefficient, a drive's entry) as the exact decimal it was written as."""
    return sympy.Rational(repr(float(value)))


class SerialRows:
    """The kinematics of one serial DH chain from frame 0, in product form, as the textbook writes it.

    Row r turns with θ_r = C_r · q + θ-offset (revolute) or slides with d_r = C_r · q + d-offset
    (prismatic); ``coefficients`` is C (rows × n), the identity for a plain serial table.
    """

    def __init__(self, arm: SymbolicArm, rows: tuple[DHRow, ...], where: str) -> None:
        self.arm, self.rows, self.modified = arm, rows, arm.chain.modified
        n = arm.chain.n
        self.revolute = tuple(row.kind == "revolute" for row in rows)
        self.alpha = tuple(arm.constant(row.alpha, f"{where}[{i + 1}].alpha") for i, row in enumerate(rows))
        self.theta = tuple(arm.constant(row.theta, f"{where}[{i + 1}].theta") for i, row in enumerate(rows))
        self.coefficients = tuple(tuple(exact(c) for c in row.coefficients) if row.coefficients else
                                  tuple(sympy.Integer(int(j == i)) for j in range(n)) for i, row in enumerate(rows))
        self.identity = all(c == sympy.Integer(int(i == j)) for i, row in enumerate(self.coefficients)
                            for j, c in enumerate(row)) and len(rows) == n

    @property
    def count(self) -> int:
        return len(self.rows)

    def variable(self, i: int) -> sympy.Expr:
        """Row i's joint variable C_i · q (0-based row i)."""
        return sympy.Add(*(c * q for c, q in zip(self.coefficients[i], self.arm.q)))

    def joint_angle(self, i: int) -> sympy.Expr:
        """θ_i (0-based row i)."""
        return self.variable(i) + self.theta[i] if self.revolute[i] else self.theta[i]

    def joint_offset(self, i: int) -> sympy.Expr:
        """d_i."""
        return self.rows[i].d + (self.variable(i) if not self.revolute[i] else 0)

    def groups(self, first: int, last: int) -> list[tuple[int, int]]:
        """Rows first..last (0-based, inclusive) split into runs of parallel revolute joints."""
        runs, start = [], first
        for i in range(first, last + 1):
            twist = self.alpha[i + 1] if self.modified and i < last else self.alpha[i]  # between axes i and i+1
            joins_next = i < last and self.revolute[i] and self.revolute[i + 1] and twist == 0
            if not joins_next:
                runs.append((start, i))
                start = i + 1
        return runs

    def run_angles(self, start: int, end: int) -> list[sympy.Expr]:
        """θ_start + ⋯ + θ_k for k = start..end."""
        return [sum((self.joint_angle(m) for m in range(start, k + 1)), sympy.Integer(0)) for k in range(start, end + 1)]

    def run_transform(self, start: int, end: int) -> sympy.Matrix:
        """A_start ⋯ A_end for a run of parallel joints, multiplied out in closed form."""
        if self.modified:
            return self.craig_run_transform(start, end)
        angles = self.run_angles(start, end)
        a = [self.rows[m].a for m in range(start, end + 1)]
        x = sum((am * sympy.cos(t) for am, t in zip(a, angles)), sympy.Integer(0))
        y = sum((am * sympy.sin(t) for am, t in zip(a, angles)), sympy.Integer(0))
        z = sum((self.joint_offset(m) for m in range(start, end + 1)), sympy.Integer(0))
        ct, st = sympy.cos(angles[-1]), sympy.sin(angles[-1])
        ca, sa = sympy.cos(self.alpha[end]), sympy.sin(self.alpha[end])
        return sympy.Matrix([[ct, -st * ca, st * sa, x], [st, ct * ca, -ct * sa, y], [0, sa, ca, z], [0, 0, 0, 1]])

    def craig_run_transform(self, start: int, end: int) -> sympy.Matrix:
        """^{start−1}_end T for a run of Craig's rows (α = 0 after the first), in closed form (Craig eq. 3.6).

        Rot_x(α_s) Trans_x(a_s) · Rot_z(θ_s) Trans_z(d_s) Trans_x(a_{s+1}) Rot_z(θ_{s+1}) ⋯ Trans_z(d_e)
        = Rot_x(α_s) Trans_x(a_s) · Trans(Σ_{m>s} a_m C_{s..m−1}, Σ_{m>s} a_m S_{s..m−1}, Σ d_m) Rot_z(θ_s + ⋯ + θ_e).
        """
        angles = self.run_angles(start, end)
        a = [self.rows[m].a for m in range(start + 1, end + 1)]
        x = sum((am * sympy.cos(t) for am, t in zip(a, angles)), sympy.Integer(0))
        y = sum((am * sympy.sin(t) for am, t in zip(a, angles)), sympy.Integer(0))
        z = sum((self.joint_offset(m) for m in range(start, end + 1)), sympy.Integer(0))
        ct, st = sympy.cos(angles[-1]), sympy.sin(angles[-1])
        ca, sa = sympy.cos(self.alpha[start]), sympy.sin(self.alpha[start])
        a0 = self.rows[start].a
        return sympy.Matrix([[ct, -st, 0, x + a0], [st * ca, ct * ca, -sa, y * ca - z * sa],
                             [st * sa, ct * sa, ca, y * sa + z * ca], [0, 0, 0, 1]])

    def axis_frame(self, j: int) -> int:
        """The frame carrying joint j's axis (0-based j): z_{j} in Spong's frames (j), z_{j+1} in Craig's (j + 1)."""
        return j + 1 if self.modified else j

    def transform(self, i: int, j: int) -> sympy.Matrix:
        """T_i_j (frames 0..rows), entries expanded in products of C_…, S_… (Spong eq. 3.8)."""
        T = sympy.eye(4)
        for start, end in (self.groups(i, j - 1) if j > i else []):
            T = (T * self.run_transform(start, end)).applyfunc(sympy.expand)
        return T.applyfunc(tidy)

    @cached_property
    def frames(self) -> list[sympy.Matrix]:
        """T_0_k for k = 0..rows."""
        return [self.transform(0, k) for k in range(self.count + 1)]

    @cached_property
    def frames_h(self) -> list[list[list[PolyElement]]]:
        """T_0_k in the harmonic ring (rows 0..2 of each)."""
        return [[[self.arm.harmonic(T[r, c], f"T_0_{k}") for c in range(4)] for r in range(3)]
                for k, T in enumerate(self.frames)]

    @cached_property
    def ring_rows(self) -> list[composite.Row]:
        """The rows in the ring, for :mod:`bench.symbolic.composite`."""
        arm = self.arm
        try:
            return [composite.Row.of(arm.ring, row.kind, self.joint_angle(i), self.alpha[i],
                                     arm.harmonic(row.a, f"dh[{i + 1}].a"), arm.harmonic(self.joint_offset(i), f"dh[{i + 1}].d"))
                    for i, row in enumerate(self.rows)]
        except NotTrigPolynomial as exc:  # cos or sin of a constant angle is irrational (α = π/3: sin α = √3/2)
            raise BenchInputError(arm.chain.source, f"a DH angle whose cos or sin is not rational ({exc}): the exact "
                                  "symbolic derivation takes constant angles that are multiples of pi/2") from None

    def to_coordinates(self, columns: list[list]) -> list[list]:
        """Per-row columns ∂(·)/∂θ_r as columns over q: col_k = Σ_r C_rk col_r (the chain rule through θ = C q)."""
        if self.identity:
            return columns
        out = []
        for k in range(self.arm.chain.n):
            column = [self.arm.zero_like(v) for v in columns[0]]
            for c, row_column in zip(self.coefficients, columns):
                if c[k] != 0:
                    column = [acc + self.arm.scale(v, c[k]) for acc, v in zip(column, row_column)]
            out.append(column)
        return out

    def congruence(self, M: list[list[PolyElement]]) -> list[list[PolyElement]]:
        """A matrix over the rows as one over q: Cᵀ M C (a quadratic form ½ θ̇ᵀ M θ̇ with θ̇ = C q̇)."""
        if self.identity:
            return M
        n, ring = self.arm.chain.n, self.arm.ring
        C = [[ring.constant(c) for c in row] for row in self.coefficients]
        MC = [[sum((M[r][s] * C[s][l] for s in range(self.count) if self.coefficients[s][l] != 0), ring.ring.zero)
               for l in range(n)] for r in range(self.count)]
        return [[sum((C[r][k] * MC[r][l] for r in range(self.count) if self.coefficients[r][k] != 0), ring.ring.zero)
                 for l in range(n)] for k in range(n)]


class SymbolicArm:
    """The symbolic derivation of one arm (its main chain and branches); every quantity computed once, on demand."""

    def __init__(self, chain: Chain) -> None:
        self.chain = chain
        n = chain.n
        self.q, self.qd, self.qdd = joint_symbols(n), joint_symbols(n, "qd"), joint_symbols(n, "qdd")
        clash = {s.name for s in chain.parameters} & {s.name for s in self.q + self.qd + self.qdd}
        if clash:
            raise BenchInputError(chain.source, f"parameter name {', '.join(sorted(clash))} clashes with a joint variable")
        self.revolute = tuple(row.kind == "revolute" for row in chain.rows)
        polynomial = [q for q, r in zip(self.q, self.revolute) if not r] + list(chain.parameters)
        self.ring = HarmonicRing([q for q, r in zip(self.q, self.revolute) if r], polynomial)
        self.chains = (SerialRows(self, chain.rows, "dh"),
                       *(SerialRows(self, rows, f"chains[{i + 1}].dh") for i, rows in enumerate(chain.branches)))
        self.main = self.chains[0]

    # -- helpers ------------------------------------------------------------------
    def constant(self, expr: sympy.Expr, where: str) -> sympy.Expr:
        """An angle entry resolved through the parameter definitions to an exact constant."""
        for _ in range(len(self.chain.definitions) + 1):
            if not expr.free_symbols:
                return sympy.nsimplify(expr, [sympy.pi]) if expr.atoms(sympy.Float) else expr
            expr = expr.xreplace(self.chain.definitions)
        raise BenchInputError(self.chain.source, f"{where}: angle {expr} must be a constant for the symbolic derivation")

    def harmonic(self, expr: sympy.Expr, where: str) -> PolyElement:
        try:
            return self.ring.from_expr(expr)
        except NotTrigPolynomial as exc:
            raise BenchInputError(self.chain.source, f"{where}: not a trigonometric polynomial ({exc})") from None

    def render(self, p: PolyElement) -> sympy.Expr:
        return self.ring.to_expr(p)

    @cached_property
    def derived(self) -> dict[sympy.Symbol, sympy.Expr]:
        """The parameters the spec defines by others (m4 = m2 + m_cw), floats as the decimals written."""
        return {s: v.xreplace({f: exact(f) for f in v.atoms(sympy.Float)})
                for s, v in self.chain.definitions.items() if isinstance(v, sympy.Expr) and v.free_symbols}

    def vanishes(self, coefficient: sympy.Expr) -> bool:
        """Whether a coefficient is identically zero once the derived parameters are written out: a
        balance the spec builds in (the five-bar's m3 l2 lc3 = m4 l1 lc4, Spong §7.4.3). Exact (rational
        functions); a coefficient that uses no derived parameter, or grows past a budget, is kept."""
        if not coefficient.free_symbols & self.derived.keys():
            return False
        for _ in range(len(self.derived) + 1):
            if not coefficient.free_symbols & self.derived.keys():
                break
            coefficient = coefficient.xreplace(self.derived)
            if sympy.count_ops(coefficient) > VANISHING_BUDGET:
                return False
        return not coefficient.free_symbols & self.derived.keys() and sympy.cancel(sympy.together(coefficient)) == 0

    def scale(self, value: object, factor: sympy.Rational) -> object:
        """``factor`` times a ring element or a sympy expression."""
        return value * self.ring.constant(factor) if isinstance(value, PolyElement) else factor * value

    def zero_like(self, value: object) -> object:
        return self.ring.ring.zero if isinstance(value, PolyElement) else sympy.Integer(0)

    # -- kinematics of the main chain (product form, as the textbook writes it) ----------
    def transform(self, i: int, j: int) -> sympy.Matrix:
        """T_i_j (frames 0..n of the main chain), entries expanded in products of C_…, S_… (Spong eq. 3.8)."""
        return self.main.transform(i, j)

    @property
    def frames(self) -> list[sympy.Matrix]:
        """T_0_k for k = 0..n."""
        return self.main.frames

    def jacobian(self, k: int) -> sympy.Matrix:
        """Geometric Jacobian (6 × n) of the origin of frame k, in frame 0 (Spong eqs. 4.64, 4.65).

        Column j is built from joint j's axis frame (:meth:`SerialRows.axis_frame`): z_{j−1}, o_{j−1} for a
        standard table, z_j, o_j for a modified one; then over q through θ = C q (coupled rows).
        """
        main, T = self.main, self.main.frames
        columns = []
        for j in range(self.chain.n):
            z, o = list(T[main.axis_frame(j)][:3, 2]), list(T[main.axis_frame(j)][:3, 3])
            if j >= k:
                columns.append([sympy.Integer(0)] * 6)
            elif main.revolute[j]:
                columns.append(cross(z, [a - b for a, b in zip(T[k][:3, 3], o)]) + z)
            else:
                columns.append(z + [sympy.Integer(0)] * 3)
        J = sympy.Matrix(main.to_coordinates(columns)).T
        return J.applyfunc(lambda e: tidy(sympy.expand(e)))

    # -- dynamics (harmonic ring) -------------------------------------------------
    def ring_body(self, body: Body) -> composite.RingBody:
        """A body's mass, centre of mass and inertia about it (frame axes) in the ring."""
        where = f"body {body.name}"
        com = [self.harmonic(c, where + " com") for c in body.com]
        ixx, iyy, izz, ixy, ixz, iyz = (self.harmonic(c, where + " inertia") for c in body.inertia)
        inertia = [[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]]
        return composite.RingBody(body.frame, self.harmonic(body.mass, where + " mass"), com, inertia)

    @cached_property
    def moving(self) -> list[Body]:
        """The bodies that move (a body on frame 0 never does)."""
        return [b for b in self.chain.bodies if b.frame > 0]

    def bodies_on(self, index: int) -> list[composite.RingBody]:
        """The moving bodies of serial chain ``index`` in the ring."""
        return [self.ring_body(b) for b in self.moving if b.chain == index]

    def row_inertia_h(self, index: int) -> list[list[PolyElement]]:
        """D over the rows θ of serial chain ``index`` by composite rigid bodies (:func:`composite.inertia_matrix`)."""
        rows = self.chains[index]
        bodies = self.bodies_on(index)
        if not bodies:
            return [[self.ring.ring.zero] * rows.count for _ in range(rows.count)]
        return composite.inertia_matrix(self.ring, rows.ring_rows, bodies, self.chain.convention)

    def coordinate_inertia(self, row_inertia: Callable[[int], list[list[PolyElement]]]) -> list[list[PolyElement]]:
        """D(q) = Σ_chains Cᵀ D_rows C + Σ_a J_a t_a t_aᵀ: every chain's share through θ = C q (Spong eq. 7.45),
        and each base-mounted rotor's, ½ J_a (t_a · q̇)² of kinetic energy (Spong §7.4, ch. 8)."""
        n, ring = self.chain.n, self.ring
        D = [[ring.ring.zero] * n for _ in range(n)]
        for index, rows in enumerate(self.chains):
            share = rows.congruence(row_inertia(index))
            D = [[a + b for a, b in zip(u, v)] for u, v in zip(D, share)]
        for rotor in self.chain.rotors:
            J, t = self.harmonic(rotor.inertia, "rotor_inertia"), [exact(x) for x in rotor.drives]
            D = [[D[k][l] + J * ring.constant(t[k] * t[l]) if t[k] * t[l] != 0 else D[k][l] for l in range(n)]
                 for k in range(n)]
        return [[ring.drop_vanishing(e, self.vanishes) if self.derived else e for e in row] for row in D]

    @cached_property
    def inertia_h(self) -> list[list[PolyElement]]:
        """D(q), each chain's D_rows by composite rigid bodies."""
        return self.coordinate_inertia(self.row_inertia_h)

    # -- the references the fast paths are tested against: Spong's frame-0 sums ---------
    def body_terms(self, body: Body) -> tuple[PolyElement, Vector, list[Vector], list[Vector], list[list[PolyElement]]]:
        """Mass, centre of mass in frame 0, J_v and J_ω columns (the latter in the body frame) over the rows
        of the body's chain, and its inertia."""
        rows = self.chains[body.chain]
        T = rows.frames_h[body.frame]
        inertials = self.ring_body(body)
        com = inertials.com
        p = [sum((T[r][c] * com[c] for c in range(3)), T[r][3]) for r in range(3)]
        zero = [self.ring.ring.zero] * 3
        jv, jw = [], []
        for j in range(rows.count):
            if j >= body.frame:
                jv.append(zero), jw.append(zero)
                continue
            axis = rows.frames_h[rows.axis_frame(j)]
            z = [axis[r][2] for r in range(3)]
            if rows.revolute[j]:
                o = [axis[r][3] for r in range(3)]
                jv.append(cross(z, [a - b for a, b in zip(p, o)]))
                jw.append([sum((T[r][c] * z[r] for r in range(3)), self.ring.ring.zero) for c in range(3)])  # R^T z
            else:
                jv.append(z), jw.append(zero)
        return inertials.mass, p, jv, jw, [list(r) for r in inertials.inertia]

    @cached_property
    def moving_bodies(self) -> list[tuple]:
        return [self.body_terms(b) for b in self.moving]

    def jacobian_sum_row_inertia_h(self, index: int) -> list[list[PolyElement]]:
        """D over the rows of chain ``index`` as Spong writes eq. 7.45, from frame-0 Jacobians,
        J_ω^T R I R^T J_ω = (R^T J_ω)^T I (R^T J_ω). Slow on long chains."""
        rows, zero = self.chains[index].count, self.ring.ring.zero
        D = [[zero] * rows for _ in range(rows)]
        for body, (mass, _, jv, jw, inertia) in zip(self.moving, self.moving_bodies):
            if body.chain != index:
                continue
            Iw = [[sum((inertia[r][c] * jw[j][c] for c in range(3) if inertia[r][c]), zero) for r in range(3)]
                  for j in range(rows)]
            for k in range(rows):
                for j in range(k, rows):
                    D[k][j] = D[k][j] + mass * dot(jv[k], jv[j]) + dot(jw[k], Iw[j])
        for k in range(rows):
            for j in range(k):
                D[k][j] = D[j][k]
        return D

    @cached_property
    def jacobian_sum_inertia_h(self) -> list[list[PolyElement]]:
        """D(q) from Spong's sums (the reference :attr:`inertia_h` is tested against)."""
        return self.coordinate_inertia(self.jacobian_sum_row_inertia_h)

    @cached_property
    def christoffel_h(self) -> dict[tuple[int, int, int], PolyElement]:
        """c_ijk (0-based keys) from the symbolic ∂D/∂q (Spong eq. 7.52): ½ ∂d_kj/∂q_i + ½ ∂d_ki/∂q_j − ½ ∂d_ij/∂q_k,
        each ½ ∂d/∂q taken once (D is symmetric: ∂d_kj = ∂d_jk)."""
        n, D, half = self.chain.n, self.inertia_h, sympy.Rational(1, 2)
        dD: dict[tuple[int, int, int], PolyElement] = {}  # [i, k, j]: ½ ∂d_kj/∂q_i, k ≤ j
        for i in range(n):
            for k in range(n):
                for j in range(k, n):
                    dD[i, k, j] = dD[i, j, k] = self.ring.diff(D[k][j], self.q[i], half)
        c = {}
        for k in range(n):
            for i in range(n):
                for j in range(i, n):
                    c[i, j, k] = c[j, i, k] = dD[i, k, j] + dD[j, k, i] - dD[k, i, j]
        return c

    def link_potential_h(self, frame: int | None) -> PolyElement:
        """P of the bodies on one frame of the main chain (all bodies of every chain if None): −Σ m_b g^T r_cb
        (Spong eq. 7.55), each chain's mass moments carried down its rows (:func:`composite.potential_energy`)."""
        g = [self.harmonic(x, "gravity") for x in self.chain.gravity]
        total = self.ring.ring.zero
        for index, rows in enumerate(self.chains):
            bodies = [self.ring_body(b) for b in self.moving if b.chain == index
                      and (frame is None or b.frame == frame and index == 0)]
            if bodies:
                total = total + composite.potential_energy(self.ring, rows.ring_rows, bodies, g, self.chain.convention)
        return self.ring.drop_vanishing(total, self.vanishes) if self.derived else total

    def frame0_potential_h(self, frame: int | None) -> PolyElement:
        """:meth:`link_potential_h` from the frame-0 centres of mass (the reference it is tested against)."""
        g = [self.harmonic(x, "gravity") for x in self.chain.gravity]
        total = self.ring.ring.zero
        for body, (mass, p, *_) in zip(self.moving, self.moving_bodies):
            if frame is None or body.frame == frame and body.chain == 0:
                total = total - mass * dot(g, p)
        return self.ring.drop_vanishing(total, self.vanishes) if self.derived else total

    @cached_property
    def gravity_h(self) -> list[PolyElement]:
        """φ_k = ∂P/∂q_k (Spong eq. 7.55), exactly in the ring."""
        P = self.link_potential_h(None)
        return [self.ring.diff(P, q) for q in self.q]

    def elements(self, name: str) -> list[PolyElement]:
        """The ring elements of D, c, phi, P or P_k (canonical name), row-major: D[k, j] at k n + j,
        c[i, j, k] at (i n + j) n + k; d_kj and d_jk (c_ijk and c_jik) are the same object."""
        n = self.chain.n
        if name == "D":
            return [e for row in self.inertia_h for e in row]
        if name == "c":
            return [self.christoffel_h[i, j, k] for i in range(n) for j in range(n) for k in range(n)]
        if name == "phi":
            return self.gravity_h
        if name == "P":
            return [self.link_potential_h(None)]
        if name.startswith("P_"):
            return [self.link_potential_h(int(name[2:]))]
        raise ValueError(f"{name} is not a quantity of the harmonic ring")

    # -- rendered quantities ------------------------------------------------------
    def inertia(self) -> sympy.Matrix:
        """D(q), product-to-sum form."""
        return sympy.Matrix([[self.render(e) for e in row] for row in self.inertia_h])

    def christoffel(self) -> sympy.Array:
        """c_ijk as an n×n×n array, index [i, j, k] 0-based."""
        n = self.chain.n
        return sympy.Array([[[self.render(self.christoffel_h[i, j, k]) for k in range(n)] for j in range(n)] for i in range(n)])

    def potential(self, frame: int | None = None) -> sympy.Expr:
        """P(q) (all bodies) or the potential energy of the bodies riding on one frame."""
        return self.render(self.link_potential_h(frame))

    def gravity(self) -> sympy.Matrix:
        """φ(q) = ∂P/∂q (Spong eq. 7.55)."""
        return sympy.Matrix([self.render(e) for e in self.gravity_h])

    def equations_of_motion(self) -> sympy.Matrix:
        """τ(q, q̇, q̈) of :func:`motion_equations`."""
        return motion_equations(self.inertia(), self.christoffel(), self.gravity(), self.qd, self.qdd)


def motion_equations(D: object, c: object, phi: object, qd: tuple[sympy.Symbol, ...],
                     qdd: tuple[sympy.Symbol, ...]) -> sympy.Matrix:
    """τ_k = Σ_j d_kj q̈_j + Σ_ij c_ijk q̇_i q̇_j + φ_k (Spong eq. 7.57), grouped by q̈ and q̇ q̇.

    D[k, j], c[i, j, k] and phi[k] index the rendered quantities (sympy or object arrays).
    """
    n, tau = len(qd), []
    for k in range(n):
        terms = [D[k, j] * qdd[j] for j in range(n)]  # type: ignore[index]
        for i in range(n):
            terms.append(c[i, i, k] * qd[i] ** 2)  # type: ignore[index]
            terms += [(c[i, j, k] + c[j, i, k]) * qd[i] * qd[j] for j in range(i + 1, n)]  # type: ignore[index]
        tau.append(sympy.Add(*terms, phi[k]))  # type: ignore[index]
    return sympy.Matrix(tau)
