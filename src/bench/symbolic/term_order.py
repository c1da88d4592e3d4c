"""sympy's default order of the terms of a sum, in time linear in the number of terms."""

from __future__ import annotations

from collections.abc import Callable

import sympy
from sympy.core.exprtools import decompose_power


def ordered_terms(expr: sympy.Add, sort_key: Callable[[sympy.Basic], object] = sympy.default_sort_key) -> list[sympy.Expr]:
    """``expr.as_ordered_terms()`` (sympy's default lex order), in time linear in the number of terms.

    sympy builds a dense exponent vector over every generator of the sum for every term; in a
    7-joint D each cos(k·q) is a generator, so that is quadratic. The same order from sparse
    keys: a term's key lists (index of the generator, −exponent) in generator order, positive
    exponents before the end marker (index ``k``) and negative ones after it (at ``2k − index``),
    which compares as sympy's negated dense vector does; then the complex coefficient, as sympy.
    """
    def number_first(x: sympy.Expr) -> bool:
        return not isinstance(x, (sympy.Number, sympy.NumberSymbol))

    args = sorted(sympy.Add.make_args(expr), key=number_first)  # sympy's special case: 2 − 3 x stays so
    if len(args) == 2 and isinstance(args[0], (sympy.Number, sympy.NumberSymbol)) and isinstance(args[1], sympy.Mul):
        factors = sorted(sympy.Mul.make_args(args[1]), key=number_first)
        if len(factors) == 2 and isinstance(factors[0], sympy.Number) and args[0].is_positive and factors[0].is_negative:
            return args
    terms = []
    gens: set[sympy.Expr] = set()
    for term in sympy.Add.make_args(expr):
        coeff, rest = term.as_coeff_Mul()
        value = complex(float(coeff)) if coeff.is_Rational or coeff.is_Float else complex(coeff)
        powers = {}
        if rest is not sympy.S.One:
            for factor in sympy.Mul.make_args(rest):
                if factor.is_number:
                    try:
                        value *= complex(factor)
                    except (TypeError, ValueError):
                        pass
                    else:
                        continue
                if not factor.is_commutative:
                    return expr.as_ordered_terms()
                base, exp = decompose_power(factor)
                powers[base] = exp
                gens.add(base)
        terms.append((term, value, powers))
    index = {g: i for i, g in enumerate(sorted(gens, key=sort_key))}  # ``sort_key``: default_sort_key's value
    k = len(index)

    def key(entry: tuple[sympy.Expr, complex, dict]) -> tuple:
        _, value, powers = entry
        monomial = sorted((index[b], e) for b, e in powers.items())
        sparse = [(i, -e) for i, e in monomial if e > 0] + [(k,)] + [(2 * k - i, -e) for i, e in monomial if e < 0]
        return tuple(sparse), ((bool(value.imag), value.imag), (value.real, value.imag))

    return [entry[0] for entry in sorted(terms, key=key)]


class FastOrder:
    """A printer mixin: long sums ordered by :func:`ordered_terms` (sympy's order, without its quadratic cost)."""

    def _as_ordered_terms(self, expr: sympy.Expr, order: str | None = None) -> list[sympy.Expr]:
        if (order or self.order) is None and expr.is_Add:  # type: ignore[attr-defined]
            return ordered_terms(expr)
        return super()._as_ordered_terms(expr, order)  # type: ignore[misc]
