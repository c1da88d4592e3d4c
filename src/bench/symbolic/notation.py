"""The textbook's notation for printing derived expressions, as text and as LaTeX.

cos(q2 + q3) prints as C23 (LaTeX ``C_{23}``), sin q1 as S1; parameter symbols
keep their names, subscripted in LaTeX (l1 → l_{1}, lc1 → l_{c1}, Im2 → I_{m2});
joint velocities and accelerations qd1, qdd1 print as q̇1, q̈1. A transform T_i_j is named as the
arm's convention writes it: T^i_j in Spong's, ^i_j T (text ⁰₁T) in Craig's.
"""

from __future__ import annotations

import re

import sympy
from sympy.printing.latex import LatexPrinter
from sympy.printing.str import StrPrinter

from bench.symbolic.sum_printer import FastText
from bench.symbolic.term_order import FastOrder, ordered_terms  # noqa: F401 - ordered_terms: notation's, as before

JOINT = re.compile(r"^q(\d+)$")
NAME = re.compile(r"^([A-Za-z])([A-Za-z]*)(\d*)$")
SUPERSCRIPT = str.maketrans("0123456789", "⁰¹²³⁴⁵⁶⁷⁸⁹")
SUBSCRIPT = str.maketrans("0123456789", "₀₁₂₃₄₅₆₇₈₉")


def transform_name(i: int, j: int, modified: bool, latex: bool = False) -> str:
    """The name of the transform from frame j to frame i: Spong's T_i_j (T^{i}_{j}) or Craig's ^i_j T.

    Craig (eq. 3.6) writes the pose of frame j in frame i with both indices before the letter,
    ^{i}_{j}T; as text the indices are set as super- and subscripts, ⁰₁T.
    """
    if modified:
        return f"{{}}^{{{i}}}_{{{j}}}T" if latex else f"{str(i).translate(SUPERSCRIPT)}{str(j).translate(SUBSCRIPT)}T"
    return f"T^{{{i}}}_{{{j}}}" if latex else f"T_{i}_{j}"


def angle_indices(arg: sympy.Expr) -> str | None:
    """'23' for q2 + q3 (unit coefficients, as C_23 abbreviates), else None."""
    terms = sympy.Add.make_args(arg)
    indices = []
    for t in terms:
        match = JOINT.match(t.name) if t.is_Symbol else None
        if match is None:
            return None
        indices.append(int(match.group(1)))
    indices.sort()
    return ("" if max(indices) < 10 else ",").join(map(str, indices))


_TRIG_TEXT: dict[tuple[type, sympy.Expr], str] = {}  # a 7-joint D prints thousands of harmonics, many times over


class TextbookText(FastText, StrPrinter):
    """sympy's str printer with C23, S1 for cos, sin of joint-angle sums (sums and products by :class:`FastText`)."""

    def _print_trig(self, expr: sympy.Expr, letter: str) -> str:
        key = (type(self), expr)
        if key not in _TRIG_TEXT:
            indices = angle_indices(expr.args[0])
            _TRIG_TEXT[key] = f"{letter}{indices}" if indices else super()._print_Function(expr)
        return _TRIG_TEXT[key]

    def _print_cos(self, expr: sympy.Expr) -> str:
        return self._print_trig(expr, "C")

    def _print_sin(self, expr: sympy.Expr) -> str:
        return self._print_trig(expr, "S")

    def _print_Symbol(self, expr: sympy.Symbol) -> str:
        for prefix, mark in (("qdd", "q̈"), ("qd", "q̇")):
            if re.fullmatch(prefix + r"\d+", expr.name):
                return mark + expr.name[len(prefix):]
        return expr.name


class TextbookLatex(FastOrder, LatexPrinter):
    """sympy's LaTeX printer with C_{23}, S_{1} and subscripted parameter names."""

    def _print_trig(self, expr: sympy.Expr, letter: str, exp: str | None) -> str:
        indices = angle_indices(expr.args[0])
        if not indices:
            return LatexPrinter({"full_prec": False})._print_Function(expr, exp=exp)  # the default, not our override
        return f"{letter}_{{{indices}}}" + (f"^{{{exp}}}" if exp else "")

    def _print_cos(self, expr: sympy.Expr, exp: str | None = None) -> str:
        return self._print_trig(expr, "C", exp)

    def _print_sin(self, expr: sympy.Expr, exp: str | None = None) -> str:
        return self._print_trig(expr, "S", exp)

    def _print_Symbol(self, expr: sympy.Symbol, style: str = "plain") -> str:
        for prefix, mark in (("qdd", r"\ddot{q}"), ("qd", r"\dot{q}"), ("q", "q")):
            if re.fullmatch(prefix + r"\d+", expr.name):
                return f"{mark}_{{{expr.name[len(prefix):]}}}"
        match = NAME.match(expr.name)
        if match and (match.group(2) or match.group(3)):
            return f"{match.group(1)}_{{{match.group(2)}{match.group(3)}}}"
        return super()._print_Symbol(expr, style=style)


class ClaimText(TextbookText):
    """The textbook text in claim syntax: C23, S1 (claims read them), but qd1, qdd1 as written in a claim."""

    def _print_Symbol(self, expr: sympy.Symbol) -> str:
        return expr.name


_TEXT_PRINTERS: dict[type, StrPrinter] = {}  # one of each: the sort keys and floats they remember are reused


def _text_printer(cls: type) -> StrPrinter:
    if cls not in _TEXT_PRINTERS:
        _TEXT_PRINTERS[cls] = cls({"full_prec": False})
    return _TEXT_PRINTERS[cls]


def claim_text(expr: sympy.Expr) -> str:
    """Text that can be pasted back into a claims file as a claim."""
    return _text_printer(ClaimText).doprint(expr)


def text(expr: sympy.Expr) -> str:
    """Plain-text textbook form."""
    return _text_printer(TextbookText).doprint(expr)


def latex(expr: sympy.Expr) -> str:
    """LaTeX textbook form."""
    return TextbookLatex({"full_prec": False}).doprint(expr)


def latex_terms(text: str) -> list[str]:
    """A LaTeX expression split at its top-level ``+`` and ``-`` (outside braces and \\left … \\right),
    each piece keeping its sign: the places where a long line may break."""
    pieces, depth, start, i = [], 0, 0, 0
    while i < len(text):
        if text.startswith("\\left", i):
            depth, i = depth + 1, i + 5
            continue
        if text.startswith("\\right", i):
            depth, i = depth - 1, i + 6
            continue
        char = text[i]
        depth += {"{": 1, "}": -1}.get(char, 0)
        if depth == 0 and text.startswith((" + ", " - "), i) and i > start:
            pieces.append(text[start:i].strip())
            start = i + 1
        i += 1
    pieces.append(text[start:].strip())
    return [p for p in pieces if p]


def latex_lines(text: str, width: int = 72) -> list[str]:
    """A long LaTeX expression as lines of at most about ``width`` characters, broken before a + or −."""
    lines: list[str] = []
    for piece in latex_terms(text):
        if lines and len(lines[-1]) + len(piece) + 1 <= width:
            lines[-1] += " " + piece
        elif len(piece) > width and (inside := _parenthesized(piece)) is not None:
            head, inner, tail = inside  # a long factor (…): broken inside, each line's delimiters balanced
            parts = latex_lines(inner, width - 10)
            if len(parts) == 1:
                lines.append(piece)
                continue
            lines.append(rf"{head}\left({parts[0]}\right.")
            lines += [rf"\left.{part}\right." for part in parts[1:-1]]
            lines.append(rf"\left.{parts[-1]}\right){tail}")
        else:
            lines.append(piece)
    return lines


def _parenthesized(piece: str) -> tuple[str, str, str] | None:
    """(before, inside, after) of the one top-level ``\\left( … \\right)`` of a term, or None."""
    start = piece.find(r"\left(")
    if start < 0:
        return None
    depth, i = 0, start
    while i < len(piece):
        if piece.startswith(r"\left", i):
            depth += 1
        elif piece.startswith(r"\right", i):
            depth -= 1
            if depth == 0:
                if not piece.startswith(r"\right)", i):
                    return None
                return piece[:start], piece[start + 6:i], piece[i + 7:]
        i += 1
    return None


def latex_aligned(rows: list[tuple[str, str]], width: int = 72) -> str:
    """Equations ``lhs = rhs`` as one display-math block (``aligned``), long right-hand sides broken over lines."""
    out = []
    for lhs, rhs in rows:
        lines = latex_lines(rhs, width) if r"\begin" not in rhs else [rhs]
        out.append(f"{lhs} &= {lines[0]}")
        out += [rf"&\quad {line}" for line in lines[1:]]
    return "\\[\n\\begin{aligned}\n" + " \\\\\n".join(out) + "\n\\end{aligned}\n\\]"


def latex_matrix(rows: list[list[sympy.Expr]]) -> str:
    """A bmatrix of the entries."""
    body = " \\\\\n".join(" & ".join(latex(e) for e in row) for row in rows)
    return "\\begin{bmatrix}\n" + body + "\n\\end{bmatrix}"
