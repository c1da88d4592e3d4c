"""Numpy source code for sympy expressions, with common-subexpression elimination.

The code is plain Python text, so it can be cached on disk next to the
expressions and turned back into a function in milliseconds (no re-lambdify).
The function takes q, q̇, q̈ as (N, n) arrays and a mapping of parameter
names to numbers (or (N,) arrays), and returns one (N,) array per expression.

The text may come back from the on-disk cache, which is untrusted input, so
:func:`compile_source` checks it against a whitelist of the shapes
:func:`numpy_source` writes before ``exec`` (and runs it without builtins), and
:func:`numpy_source` refuses a symbol whose name is not a plain identifier.
"""

from __future__ import annotations

import ast
import functools
import re
import types
from collections.abc import Callable, Mapping, Sequence

import numpy as np
import sympy
from sympy.printing.numpy import NumPyPrinter

from bench.spec.expressions import UnsafeCode, check_name

Evaluator = Callable[[np.ndarray, np.ndarray, np.ndarray, Mapping[str, object]], list[np.ndarray]]

ARGUMENTS = ("q", "qd", "qdd", "p")
# What the generated code may use of numpy (the printer writes ``numpy.NAME``).
NUMPY_NAMES = ("sin", "cos", "tan", "arcsin", "arccos", "arctan", "arctan2", "sqrt", "exp", "log", "abs", "sign",
               "pi", "e")
_NUMPY = types.SimpleNamespace(**{name: getattr(np, name) for name in NUMPY_NAMES})
_CSE_NAME = re.compile(r"_x\d+")
MAX_EXPONENT = 64  # of a constant power in generated code


def numpy_source(exprs: Sequence[sympy.Expr], joint_symbols: Mapping[str, Sequence[sympy.Symbol]]) -> str:
    """Source of ``evaluate(q, qd, qdd, p)`` returning the expressions' values.

    Each distinct function call (cos(q1 + q2), …) is computed once, into a local ``_xN``; a sum
    of more than :data:`CHUNK` terms is accumulated in locals ``CHUNK`` terms at a time (Python's
    parser refuses a few thousand nested ``+``). Both are linear in the size of the expressions,
    unlike :func:`sympy.cse`, whose cost on the inertia matrix of a 7-joint arm is prohibitive.

    Args:
        exprs: the expressions.
        joint_symbols: ``{"q": (q1, …), "qd": (…), "qdd": (…)}``: symbols read from the
            columns of the arrays of that name; every other free symbol is read from ``p``.
    """
    columns = {s: f"{array}[..., {i}]" for array, symbols in joint_symbols.items() for i, s in enumerate(symbols)}
    exprs = [sympy.sympify(e, strict=True) for e in exprs]
    free = sorted(set().union(*(e.free_symbols for e in exprs)), key=lambda s: s.name)
    for s in free:
        check_name(s.name)
    lines = ["def evaluate(q, qd, qdd, p):"]
    for s in free:
        lines.append(f"    {s.name} = {columns.get(s, f'p[{s.name!r}]')}")
    printer = _LinePrinter(lines)
    results = [printer.doprint(e) for e in exprs]
    lines.append("    return [" + ", ".join(results) + "]")
    return "\n".join(lines) + "\n"


CHUNK = 64  # terms of a sum per generated line


class _LinePrinter(NumPyPrinter):
    """NumPy printing that writes function calls and long sums' partial sums as earlier lines of ``lines``."""

    def __init__(self, lines: list[str]) -> None:
        super().__init__({"fully_qualified_modules": True, "allow_unknown_functions": False, "order": "none"})
        self.lines = lines
        self.names: dict[sympy.Basic, str] = {}  # function call -> its local
        self.count = 0

    def local(self, text: str) -> str:
        """A new local ``_xN = text``; its name."""
        name = f"_x{self.count}"
        self.count += 1
        self.lines.append(f"    {name} = {text}")
        return name

    def _print(self, expr: sympy.Basic, **kwargs: object) -> str:
        """Sums, products, integer powers and integers directly (compound factors in parentheses:
        sympy's precedence logic is most of the printing time on a 7-joint D);
        function calls once each, into a local; anything else by NumPyPrinter."""
        if isinstance(expr, sympy.Function):
            if expr not in self.names:
                self.names[expr] = self.local(super()._print(expr, **kwargs))
            return self.names[expr]
        if expr.is_Add:
            parts = [self._print(a) for a in expr.args]
            while len(parts) > CHUNK:
                parts = [self.local(" + ".join(parts[i:i + CHUNK])) for i in range(0, len(parts), CHUNK)]
            return " + ".join(parts)
        if expr.is_Mul:
            return "*".join(self.operand(a) for a in expr.args)
        if expr.is_Pow and expr.exp.is_Integer:
            base = self._print(expr.base) if expr.base.is_Symbol or expr.base.is_Function else f"({self._print(expr.base)})"
            return f"{base}**{self.operand(expr.exp)}"
        if expr.is_Integer:  # past int64 as a float (numpy.sin(10**20) is a TypeError; it fits: bench.spec.budgets)
            return str(int(expr)) if abs(int(expr)) < 2**63 else repr(float(expr))
        return super()._print(expr, **kwargs)

    def _print_Abs(self, expr: sympy.Abs, **kwargs: object) -> str:  # noqa: N802 - sympy's printer protocol
        """|x| as numpy.abs (NumPyPrinter writes the builtin abs, which the generated code may not call)."""
        return f"numpy.abs({self._print(expr.args[0])})"

    def operand(self, expr: sympy.Basic) -> str:
        """An operand of * or **: a local, a symbol, an integer power or an integer bare, anything else in parentheses."""
        text = self._print(expr)
        bare = expr.is_Symbol or expr.is_Function or (expr.is_Integer and expr >= 0) or (expr.is_Pow and expr.exp.is_Integer)
        return text if bare else f"({text})"


def compile_source(source: str) -> Evaluator:
    """The function defined by :func:`numpy_source`'s text, once :func:`check_source` accepts it."""
    tree = check_source(source)
    namespace: dict[str, object] = {"__builtins__": {}, "numpy": _NUMPY}
    exec(compile(tree, "<bench.symbolic.codegen>", "exec"), namespace)  # noqa: S102 - checked against the whitelist
    return namespace["evaluate"]  # type: ignore[return-value]


def check_source(source: str) -> ast.Module:
    """:func:`checked_source`, remembered for the last few texts (a cached quantity's text is checked
    when it is read and again when it is compiled; parsing a 7-joint D's text takes seconds)."""
    return _checked(source)


@functools.lru_cache(maxsize=8)
def _checked(source: str) -> ast.Module:
    return checked_source(source)


def checked_source(source: str) -> ast.Module:
    """The syntax tree of a source text of :func:`numpy_source`'s shape; else :class:`UnsafeCode`.

    Exactly ``def evaluate(q, qd, qdd, p):`` whose body is ``NAME = expr`` lines and a final
    ``return [expr, ...]``; an expression is numbers, earlier local names, ``+ - * / **`` (a power
    only to a constant of at most 64), ``numpy.NAME`` of :data:`NUMPY_NAMES` and calls of those,
    ``q[..., i]`` (likewise qd, qdd) and ``p['name']``.
    """
    try:
        tree = ast.parse(source, mode="exec")
    except (SyntaxError, ValueError, RecursionError, MemoryError) as exc:
        raise UnsafeCode(f"generated code does not parse ({type(exc).__name__})") from None
    function = tree.body[0] if len(tree.body) == 1 else None
    if not (isinstance(function, ast.FunctionDef) and function.name == "evaluate" and not function.decorator_list
            and function.returns is None and ast.dump(function.args) == _ARGUMENTS_DUMP and function.body):
        raise UnsafeCode("generated code is not one def evaluate(q, qd, qdd, p)")
    try:
        _SourceChecker().body(function.body)
    except RecursionError:
        raise UnsafeCode("generated code is nested too deeply") from None
    return tree


_ARGUMENTS_DUMP = ast.dump(ast.parse(f"def evaluate({', '.join(ARGUMENTS)}): pass").body[0].args)  # type: ignore[attr-defined]


class _SourceChecker:
    """Walks generated code's statements and expressions; anything off the whitelist raises UnsafeCode."""

    def __init__(self) -> None:
        self.local: set[str] = set()

    def body(self, statements: list[ast.stmt]) -> None:
        *assignments, result = statements
        for statement in assignments:
            if not (isinstance(statement, ast.Assign) and len(statement.targets) == 1
                    and isinstance(statement.targets[0], ast.Name)):
                raise UnsafeCode(f"generated code line {statement.lineno}: only NAME = expression is allowed")
            self.expression(statement.value)
            self.assign(statement.targets[0].id)
        if not (isinstance(result, ast.Return) and isinstance(result.value, ast.List)):
            raise UnsafeCode("generated code does not end in return [...]")
        for value in result.value.elts:
            self.expression(value)

    def assign(self, name: str) -> None:
        if not _CSE_NAME.fullmatch(name):
            try:
                check_name(name)
            except UnsafeCode as exc:
                raise UnsafeCode(f"generated code assigns {exc}") from None
        self.local.add(name)

    def expression(self, node: ast.AST) -> None:
        if isinstance(node, ast.Constant) and _is_number(node.value):
            return
        if isinstance(node, ast.Name) and isinstance(node.ctx, ast.Load) and node.id in self.local:
            return
        if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)):
            return self.expression(node.operand)
        if isinstance(node, ast.BinOp) and isinstance(node.op, (ast.Add, ast.Sub, ast.Mult, ast.Div, ast.Pow)):
            if isinstance(node.op, ast.Pow) and not _small_constant(node.right):
                raise UnsafeCode(f"generated code: the power {ast.unparse(node)[:80]} is not to a small constant")
            self.expression(node.left)
            return self.expression(node.right)
        if isinstance(node, ast.Call) and _is_numpy(node.func) and not node.keywords:
            for a in node.args:
                self.expression(a)
            return None
        if _is_numpy(node) or _is_column(node) or _is_parameter(node):
            return None
        raise UnsafeCode(f"generated code: {ast.unparse(node)[:80]!r} is not allowed")


def _is_number(value: object) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _small_constant(node: ast.AST) -> bool:
    """A number, its negation, or a ratio of two numbers, each at most MAX_EXPONENT in size."""
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub):
        return _small_constant(node.operand)
    if isinstance(node, ast.BinOp) and isinstance(node.op, ast.Div):
        return _small_constant(node.left) and _small_constant(node.right)
    return isinstance(node, ast.Constant) and _is_number(node.value) and abs(node.value) <= MAX_EXPONENT


def _is_numpy(node: ast.AST) -> bool:
    return (isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name) and node.value.id == "numpy"
            and node.attr in NUMPY_NAMES)


def _is_column(node: ast.AST) -> bool:
    """``q[..., i]``, ``qd[..., i]``, ``qdd[..., i]``."""
    return (isinstance(node, ast.Subscript) and isinstance(node.value, ast.Name) and node.value.id in ARGUMENTS[:3]
            and isinstance(node.slice, ast.Tuple) and len(node.slice.elts) == 2
            and isinstance(node.slice.elts[0], ast.Constant) and node.slice.elts[0].value is Ellipsis
            and isinstance(node.slice.elts[1], ast.Constant) and type(node.slice.elts[1].value) is int
            and node.slice.elts[1].value >= 0)


def _is_parameter(node: ast.AST) -> bool:
    """``p['name']``."""
    return (isinstance(node, ast.Subscript) and isinstance(node.value, ast.Name) and node.value.id == "p"
            and isinstance(node.slice, ast.Constant) and isinstance(node.slice.value, str))


def evaluate(fn: Evaluator, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray, params: Mapping[str, object]) -> np.ndarray:
    """Call an evaluator and stack its results into (N, number of expressions)."""
    q = np.atleast_2d(q)
    values = fn(q, np.atleast_2d(qd), np.atleast_2d(qdd), params)
    return np.stack([np.broadcast_to(np.asarray(v, dtype=float), q.shape[:1]) for v in values], axis=1)
