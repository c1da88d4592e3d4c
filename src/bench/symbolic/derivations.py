"""Named derived quantities (T_i_j, J_k, D, c, φ, P, τ) with their numeric code, cached.

A quantity name is what ``bench derive`` and claims files use:

=========  ==============================================  ========
``T_i_j``  T_i_j, frame j in frame i (0 ≤ i < j ≤ n)         4 × 4
``J_k``    geometric Jacobian of frame k's origin, frame 0   6 × n
``D``      inertia matrix D(q)                              n × n
``c``      Christoffel symbols c_ijk, index [i, j, k]       n × n × n
``phi``    gravity vector φ(q)                              n
``P``      potential energy P(q); ``P_k`` of link k only    scalar
``tau``    equations of motion τ(q, q̇, q̈)                  n
=========  ==============================================  ========
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from functools import cached_property

import numpy as np
import sympy

from bench.spec import budgets
from bench.spec.errors import BenchInputError
from bench.spec.expressions import UnsafeCode, check_name
from bench.spec.robot_spec import RobotSpec
from bench.symbolic import cache, codegen
from bench.symbolic.chain import Chain, SymbolicArm, joint_symbols

TITLES = {"T": "forward kinematics", "J": "geometric Jacobian", "D": "inertia matrix D(q)", "c": "Christoffel symbols",
          "phi": "gravity vector φ(q) = ∂P/∂q", "P": "potential energy", "tau": "equations of motion τ"}


class UnknownQuantity(ValueError):
    """A quantity name that does not exist for this chain."""


def canonical(name: str, n: int) -> str:
    """The canonical quantity name (``T`` → ``T_0_n``, ``J`` → ``J_n``), or UnknownQuantity."""
    if name == "T":
        return f"T_0_{n}"
    if name == "J":
        return f"J_{n}"
    if name in ("D", "c", "phi", "P", "tau"):
        return name
    if m := re.fullmatch(r"T_(\d+)_(\d+)", name):
        i, j = int(m.group(1)), int(m.group(2))
        if not 0 <= i < j <= n:
            raise UnknownQuantity(f"{name}: need 0 <= i < j <= {n}")
        return name
    if m := re.fullmatch(r"(J|P)_(\d+)", name):
        k = int(m.group(2))
        if not 1 <= k <= n:
            raise UnknownQuantity(f"{name}: frame {k} is not one of 1..{n}")
        return name
    raise UnknownQuantity(f"unknown quantity {name!r} (T, T_i_j, J, J_k, D, c, phi, P, P_k, tau)")


@dataclass(frozen=True)
class Derived:
    """One derived quantity: its expressions (row-major) and the numpy code that evaluates them."""

    name: str
    shape: tuple[int, ...]
    exprs: tuple[sympy.Expr, ...]
    source: str

    @property
    def family(self) -> str:
        return self.name.split("_")[0]

    @property
    def title(self) -> str:
        return TITLES[self.family]

    def entry(self, index: tuple[int, ...]) -> sympy.Expr:
        """The expression at a 0-based index."""
        return self.exprs[int(np.ravel_multi_index(index, self.shape))] if self.shape else self.exprs[0]

    def array(self) -> np.ndarray:
        """The expressions as an object array of the quantity's shape."""
        return np.array(self.exprs, dtype=object).reshape(self.shape)

    @cached_property
    def evaluator(self) -> codegen.Evaluator:
        return codegen.compile_source(self.source)

    def evaluate(self, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray, params: dict[str, object]) -> np.ndarray:
        """Numeric values (N, *shape)."""
        values = codegen.evaluate(self.evaluator, q, qd, qdd, params)
        return values.reshape((len(values), *self.shape))


class Derivations:
    """The derived quantities of one chain, computed on demand and cached on disk per spec."""

    def __init__(self, chain: Chain, cache_key: str | None = None) -> None:
        if problem := budgets.at_most(budgets.SYMBOLIC_JOINTS, chain.n + sum(len(b) for b in chain.branches), "joints"):
            raise BenchInputError(chain.source, f"{problem}: {budgets.SYMBOLIC_JOINTS.what}")
        self.chain = chain
        self.cache_key = cache_key
        self.memory: dict[str, Derived] = {}
        n = chain.n
        self.joints = {"q": joint_symbols(n), "qd": joint_symbols(n, "qd"), "qdd": joint_symbols(n, "qdd")}

    @classmethod
    def for_spec(cls, spec: RobotSpec) -> Derivations:
        return cls(Chain.from_spec(spec), cache.spec_key(spec.path))

    @cached_property
    def arm(self) -> SymbolicArm:
        return SymbolicArm(self.chain)

    def get(self, name: str) -> Derived:
        """A quantity by (possibly abbreviated) name; raises UnknownQuantity."""
        name = canonical(name, self.chain.n)
        if name in self.memory:
            return self.memory[name]
        derived = self.cached(name) if self.cache_key else None
        if derived is None:
            derived = self.derive(name)
            if self.cache_key:
                cache.store(self.cache_key, name, derived.exprs, name=name, shape=[int(k) for k in derived.shape],
                                     source=derived.source)
        self.memory[name] = derived
        return derived

    def cached(self, name: str) -> Derived | None:
        """The quantity from the disk cache if its entry is well-formed: right name, shape and safe code; else None."""
        record = cache.load(self.cache_key, name)  # type: ignore[arg-type]
        if record is None:
            return None
        shape, exprs, source = record.get("shape"), record["exprs"], record.get("source")
        if (record.get("name") != name or not isinstance(shape, list) or not all(type(k) is int and k > 0 for k in shape)
                or int(np.prod(shape)) != len(exprs) or not isinstance(source, str)):
            return None
        try:
            for s in set().union(*(e.free_symbols for e in exprs)):
                check_name(s.name)  # the symbols numpy_source may print again (claims do)
            codegen.check_source(source)
        except UnsafeCode:
            return None
        return Derived(name, tuple(shape), exprs, source)

    def expressions(self, name: str) -> sympy.Expr | sympy.Matrix | sympy.Array:
        """The symbolic result of one quantity (canonical name)."""
        arm = self.arm
        if m := re.fullmatch(r"T_(\d+)_(\d+)", name):
            return arm.transform(int(m.group(1)), int(m.group(2)))
        if m := re.fullmatch(r"J_(\d+)", name):
            return arm.jacobian(int(m.group(1)))
        if m := re.fullmatch(r"P_(\d+)", name):
            return arm.potential(int(m.group(1)))
        return {"D": arm.inertia, "c": arm.christoffel, "phi": arm.gravity, "P": arm.potential,
                "tau": arm.equations_of_motion}[name]()

    def derive(self, name: str) -> Derived:
        result = self.expressions(name)
        if isinstance(result, sympy.Expr):
            shape, exprs = (), (result,)
        elif isinstance(result, sympy.MatrixBase):
            shape, exprs = (result.rows,) if name in ("phi", "tau") else result.shape, tuple(result)
        else:
            shape, exprs = tuple(int(k) for k in result.shape), tuple(sympy.flatten(result.tolist()))
        return Derived(name, shape, exprs, codegen.numpy_source(exprs, self.joints))
