"""The symbolic engine and ``bench derive``: exact algebra, textbook forms, validation against MuJoCo.

The oracle for the elbow is Spong's closed form (§7.4.1, eqs. 7.84-7.90), written out by hand
below; every comparison has a twin that breaks the model and must be caught.
"""

from __future__ import annotations

import os

import pytest
import sympy

os.environ.setdefault("MUJOCO_GL", "disable")

from bench.spec.robot_spec import load_spec  # noqa: E402
from bench.symbolic import cache  # noqa: E402
from bench.symbolic.derivations import Derivations, Derived  # noqa: E402
from bench.symbolic.harmonic import HarmonicRing, NotTrigPolynomial  # noqa: E402

q1, q2 = sympy.symbols("q1 q2", real=True)
EXAMPLES = __import__("pathlib").Path(__file__).resolve().parents[1] / "examples"


@pytest.fixture(autouse=True, scope="module")
def cache_dir(tmp_path_factory: pytest.TempPathFactory):  # noqa: ANN201
    """Derivations cache in a temporary directory, never the user's."""
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("BENCH_CACHE_DIR", str(tmp_path_factory.mktemp("bench-cache")))
        yield


def test_harmonic_form_is_canonical() -> None:
    a = sympy.Symbol("a", real=True)
    ring = HarmonicRing([q1, q2], [a])
    assert ring.from_expr(sympy.cos(q1) ** 2 + sympy.sin(q1) ** 2 - 1) == ring.ring.zero
    assert ring.from_expr(sympy.cos(q1) * sympy.cos(q2) - sympy.sin(q1) * sympy.sin(q2)) == ring.from_expr(sympy.cos(q1 + q2))
    assert ring.to_expr(ring.from_expr(2 * a * sympy.sin(q2) * sympy.cos(q2))) == a * sympy.sin(2 * q2)
    assert ring.to_expr(ring.diff(ring.from_expr(a * sympy.cos(q1 + q2)), q2)) == -a * sympy.sin(q1 + q2)
    # broken twin: a wrong identity is not mistaken for zero
    assert ring.from_expr(sympy.cos(q1) ** 2 - sympy.sin(q1) ** 2 - 1) != ring.ring.zero
    with pytest.raises(NotTrigPolynomial):
        ring.from_expr(q1 * sympy.cos(q1))


def spong_elbow(p: dict[str, sympy.Symbol]) -> dict[str, sympy.Expr]:
    """Spong eqs. 7.84-7.90 by hand, with the elbow motor (mass mm2, inertia Im2) on link 1."""
    h = -p["m2"] * p["l1"] * p["lc2"] * sympy.sin(q2)
    return {
        "d11": p["m1"] * p["lc1"] ** 2 + p["mm2"] * p["l1"] ** 2
        + p["m2"] * (p["l1"] ** 2 + p["lc2"] ** 2 + 2 * p["l1"] * p["lc2"] * sympy.cos(q2)) + p["I1"] + p["Im2"] + p["I2"],
        "d12": p["m2"] * (p["lc2"] ** 2 + p["l1"] * p["lc2"] * sympy.cos(q2)) + p["I2"],
        "d22": p["m2"] * p["lc2"] ** 2 + p["I2"],
        "c121": h, "c211": h, "c221": h, "c112": -h,
        "phi1": (p["m1"] * p["lc1"] + (p["m2"] + p["mm2"]) * p["l1"]) * p["g"] * sympy.cos(q1)
        + p["m2"] * p["lc2"] * p["g"] * sympy.cos(q1 + q2),
        "phi2": p["m2"] * p["lc2"] * p["g"] * sympy.cos(q1 + q2),
    }


def test_elbow_derivation_equals_spong_closed_form() -> None:
    spec = load_spec("elbow_direct")
    d = Derivations.for_spec(spec)
    oracle = spong_elbow(spec.symbols)
    D, c, phi = d.get("D"), d.get("c"), d.get("phi")
    ours = {"d11": D.entry((0, 0)), "d12": D.entry((0, 1)), "d22": D.entry((1, 1)),
            "c121": c.entry((0, 1, 0)), "c211": c.entry((1, 0, 0)), "c221": c.entry((1, 1, 0)), "c112": c.entry((0, 0, 1)),
            "phi1": phi.entry((0,)), "phi2": phi.entry((1,))}
    for key, expr in ours.items():
        assert sympy.simplify(expr - oracle[key]) == 0, key
    zero = [(i, j, k) for i in range(2) for j in range(2) for k in range(2)
            if (i, j, k) not in ((0, 1, 0), (1, 0, 0), (1, 1, 0), (0, 0, 1))]
    assert all(c.entry(index) == 0 for index in zero)
    # textbook product form of the kinematics
    T = d.get("T_0_2")
    l1, l2 = spec.symbols["l1"], spec.symbols["l2"]
    assert T.entry((0, 3)) == l1 * sympy.cos(q1) + l2 * sympy.cos(q1 + q2)
    assert T.entry((0, 0)) == sympy.cos(q1 + q2)


def test_derive_latex_prints_validated_textbook_forms(cli) -> None:
    run = cli("derive", "elbow_direct", "--latex")
    assert run.code == 0, run.err
    for quantity in ("[D]", "[c]", "[phi]", "[T_0_2]", "[J_2]", "[tau]"):
        line = next(l for l in run.out.splitlines() if quantity in l)
        assert line.startswith("%") and "validated against MuJoCo" in line and "NOT" not in line
    assert r"d_{12} = d_{21} &= I_{2} + l_{1} l_{c2} m_{2} C_{2} + l_{c2}^{2} m_{2}" in run.out
    assert r"c_{121} = c_{211} = c_{221} &= - l_{1} l_{c2} m_{2} S_{2}" in run.out
    assert r"\phi_{2} &= g l_{c2} m_{2} C_{12}" in run.out
    # a document: display-math blocks, long lines broken, no line longer than a page allows
    assert run.out.startswith("\\documentclass") and run.out.rstrip().endswith("\\end{document}")
    assert run.out.count("\\begin{aligned}") == 6 and "&\\quad" in run.out
    assert max(len(l) for l in run.out.splitlines() if not l.startswith(("%", "\\paragraph"))) < 110


def test_derive_latex_compiles_with_a_real_tex_engine(cli, tmp_path) -> None:
    """pdflatex on the output as it is. CI installs texlive-latex-base (.ci/run), so there it must run."""
    import shutil
    import subprocess
    if shutil.which("pdflatex") is None:
        if os.environ.get("CI"):
            pytest.fail("pdflatex missing in CI: .ci/run installs texlive-latex-base")
        pytest.skip("no pdflatex here (apt-get install texlive-latex-base)")
    for argv in (["derive", "elbow_direct", "--latex"], ["derive", "articulated_wrist", "T", "D", "--latex", "--samples", "2"],
                 ["derive", str(EXAMPLES / "assignment-3-claims.toml") + ":problem12", "T", "J", "--latex"]):
        run = cli(*argv)
        assert run.code == 0, run.err
        (tmp_path / "sheet.tex").write_text(run.out)
        result = subprocess.run(["pdflatex", "-interaction=nonstopmode", "-halt-on-error", "sheet.tex"], cwd=tmp_path,
                                capture_output=True, text=True, timeout=120)
        assert result.returncode == 0, (argv, result.stdout[-3000:])
        assert (tmp_path / "sheet.pdf").stat().st_size > 1000


def test_derive_an_inline_dh_table(cli) -> None:
    run = cli("derive", str(EXAMPLES / "assignment-3-claims.toml") + ":problem5", "T")
    assert run.code == 0 and "not validated (an inline DH table has no MuJoCo model)" in run.out
    assert "T_0_3[1,4] = l1 + q3" in run.out
    bad = cli("derive", str(EXAMPLES / "assignment-3-claims.toml") + ":nope", "T")
    assert bad.code == 2 and "no context [arms.nope]" in bad.err


def test_derive_catches_a_model_that_disagrees(cli, arm_copy) -> None:
    """Broken twin: link 2 heavier in the MJCF than in the spec; D, c, phi, tau must be flagged."""
    spec = arm_copy("elbow_direct", mjcf=[('pos="0.4 0 0" mass="1.5"', 'pos="0.4 0 0" mass="1.6"')])
    run = cli("derive", spec, "D", "c", "phi", "T")
    assert run.code == 1
    flagged = {l.split("[")[1].split("]")[0] for l in run.out.splitlines() if "NOT VALIDATED" in l}
    assert flagged == {"D", "c", "phi"}  # the kinematics T_0_2 still agrees


def test_derive_bad_quantity_is_bad_input(cli) -> None:
    run = cli("derive", "elbow_direct", "T_0_5")
    assert run.code == 2 and "elbow_direct.toml: T_0_5" in run.err and "Traceback" not in run.err


def test_derivations_are_cached_on_disk() -> None:
    """A kinematic quantity's expressions and code; a dynamic one's table and, once printed, its texts."""
    spec = load_spec("cartesian")
    key = cache.spec_key(spec.path)
    first = Derivations.for_spec(spec).get("T_0_2")
    assert cache.load(key, "T_0_2")["exprs"] == first.exprs
    cached = Derivations.for_spec(spec).cached("T_0_2")
    assert isinstance(cached, Derived) and cached.exprs == first.exprs and cached.source == first.source
    assert Derivations.for_spec(spec).get("T_0_2").exprs == first.exprs  # read back
    D = Derivations.for_spec(spec).get("D")
    assert cache.load(key, "D")["table"] == D.table.to_json() and cache.load(key, "D.text") is None
    texts = D.texts
    assert cache.load(key, "D.text")["texts"] == list(texts)
    again = Derivations.for_spec(spec).cached("D")
    assert again is not None and again.texts == texts and again.exprs == D.exprs


def test_every_shipped_arm_derives_and_validates(cli) -> None:
    for arm in ("cartesian", "articulated_wrist"):
        run = cli("derive", arm, "T", "J", "D", "phi", "--samples", "4")
        assert run.code == 0, run.out


def test_derive_judges_each_quantity_at_validates_tolerance(cli) -> None:
    """One tolerance per quantity: derive's Christoffel check (1e-9 before) and validate's agree."""
    derived = cli("derive", "elbow_direct", "c", "phi", "--json").json()["quantities"]
    checks = {c["quantity"]: c["tol"] for c in cli("validate", "elbow_direct", "--samples", "4", "--json").json()["robots"][0]["checks"]}
    tolerance = {q["quantity"]: q["validation"]["tol"] for q in derived}
    assert tolerance == {"c": checks["christoffel"], "phi": checks["gravity"]}
