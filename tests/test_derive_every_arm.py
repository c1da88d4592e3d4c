"""``bench derive`` on every shipped arm × every quantity family of ``bench derive --help``, each VALIDATED
against MuJoCo: coupled rows (the remote drive), branch chains and loops (the five-bars), base-mounted
rotors, standard and modified DH. A new arm joins by being shipped in ``models/``.

Broken twins: the same derivations with the coupled rows dropped, the branch chain dropped or the
rotor inertia dropped must disagree with MuJoCo, so the comparison can see what each part adds.
"""

from __future__ import annotations

import dataclasses
import re

import pytest
import sympy

from bench.cli.commands.arguments import shipped_arms
from bench.cli.main import build_parser
from bench.engine.mujoco_arm import MujocoArm
from bench.spec.robot_spec import load_spec
from bench.symbolic.chain import Chain, SymbolicArm
from bench.symbolic.derivations import Derivations
from bench.symbolic.derive import check_against_mujoco, derive, sampled_states
from bench.validation.compare import DEFAULT_TOL

SAMPLES = 12
CAUGHT = 1e3 * DEFAULT_TOL  # a broken twin's error: three orders of magnitude past validate's tolerance


@pytest.fixture(autouse=True, scope="module")
def cache_dir(tmp_path_factory: pytest.TempPathFactory):  # noqa: ANN201
    """Derivations cache in a temporary directory, never the user's (cold, as a new user's)."""
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("BENCH_CACHE_DIR", str(tmp_path_factory.mktemp("bench-cache")))
        yield


def help_families() -> list[str]:
    """The quantity names ``bench derive --help`` lists (T, T_i_j, J, J_k, D, c, phi, P, P_k, tau)."""
    derive_parser = build_parser()[1]["derive"]
    text = next(a.help for a in derive_parser._actions if a.dest == "quantities")  # noqa: SLF001
    return re.findall(r"[A-Za-z_]+", text.split("(default")[0])


def quantities(n: int) -> list[str]:
    """Each family once, the indexed ones at a pair or frame other than the default (T_{n−1}_n, J_1, P_1).

    One derive call per arm, so τ reuses its D, c and φ (a 7-joint arm's c and τ cold: about 15 s of CPU)."""
    names = {"T_i_j": f"T_{n - 1}_{n}", "J_k": "J_1", "P_k": "P_1"}
    return [names.get(f, f) for f in help_families()]


def test_the_help_lists_the_families_this_test_enumerates() -> None:
    assert help_families() == ["T", "T_i_j", "J", "J_k", "D", "c", "phi", "P", "P_k", "tau"]


@pytest.mark.parametrize("arm", shipped_arms())
def test_every_quantity_is_validated_against_mujoco(arm: str) -> None:
    spec, results = derive(arm, tuple(quantities(load_spec(arm).n)), samples=SAMPLES)
    for result in results:
        if result.derived.family == "P":
            assert result.check is None  # P has no MuJoCo counterpart; its gradient φ is validated
            continue
        check = result.check
        assert check is not None and check.passed, (arm, result.derived.name, check and check.worst)
        assert check.n >= SAMPLES


def mismatch(chain: Chain, arm: str, quantity: str) -> float:
    """The worst relative error against MuJoCo of ``quantity`` derived from ``chain`` (a changed chain of ``arm``,
    a shipped arm's name or a spec's path)."""
    spec = load_spec(arm)
    derived = Derivations(chain).get(quantity)
    states = sampled_states(spec, SAMPLES, 0)
    check = check_against_mujoco(derived, spec, states, MujocoArm(spec.mapping).quantities(states))
    assert check is not None and check.kind == "rel"
    return check.max_rel_err


def test_remote_drive_with_its_coupled_row_dropped_is_caught() -> None:
    chain = Chain.from_spec(load_spec("elbow_remote"))
    relative = tuple(dataclasses.replace(row, coefficients=()) for row in chain.rows)  # q2 read as the elbow's angle
    assert mismatch(chain, "elbow_remote", "D") < 1e-12  # the twin's twin: the chain as the spec gives it
    assert mismatch(dataclasses.replace(chain, rows=relative), "elbow_remote", "D") > CAUGHT


def test_five_bar_with_its_branch_chain_dropped_is_caught() -> None:
    chain = Chain.from_spec(load_spec("elbow_fivebar"))
    serial = dataclasses.replace(chain, branches=(), bodies=tuple(b for b in chain.bodies if b.chain == 0))
    assert mismatch(chain, "elbow_fivebar", "D") < 1e-12
    assert mismatch(serial, "elbow_fivebar", "D") > CAUGHT  # the crank and link 3 missing
    assert mismatch(serial, "elbow_fivebar", "phi") > CAUGHT


def test_rotor_inertia_dropped_is_caught() -> None:
    chain = Chain.from_spec(load_spec("elbow_remote"))
    assert chain.rotors and mismatch(chain, "elbow_remote", "tau") < 1e-12
    assert mismatch(dataclasses.replace(chain, rotors=()), "elbow_remote", "D") > CAUGHT
    assert mismatch(dataclasses.replace(chain, rotors=()), "elbow_remote", "tau") > CAUGHT


def test_remote_drive_D_is_spongs_in_absolute_angles() -> None:
    """Spong §7.4.2: d11 = m1 lc1² + m2 l1² + I1, d12 = m2 l1 lc2 cos(q2 − q1), d22 = m2 lc2² + I2 (+ the rotor)."""
    D = Derivations.for_spec(load_spec("elbow_remote")).get("D").array()
    m1, m2, l1, lc1, lc2, I1, I2, Jr, q1, q2 = sympy.symbols("m1 m2 l1 lc1 lc2 I1 I_link2 rotor_inertia q1 q2", real=True)
    spong = [[m1 * lc1**2 + m2 * l1**2 + I1, m2 * l1 * lc2 * sympy.cos(q2 - q1)],
             [m2 * l1 * lc2 * sympy.cos(q2 - q1), m2 * lc2**2 + I2 + Jr]]
    assert all(sympy.expand(D[i, j] - spong[i][j]) == 0 for i in range(2) for j in range(2))


def test_balanced_five_bar_D_is_diagonal_and_constant() -> None:
    """Spong §7.4.3: with m3 l2 lc3 = m4 l1 lc4 (the spec's m_cw solves it) d12 = 0 and D is constant."""
    D = Derivations.for_spec(load_spec("elbow_fivebar")).get("D").array()
    assert D[0, 1] == 0 and D[1, 0] == 0
    assert not (D[0, 0].free_symbols | D[1, 1].free_symbols) & set(sympy.symbols("q1 q2", real=True))
    unbalanced = Derivations.for_spec(load_spec("elbow_fivebar_unbalanced")).get("D").array()
    assert unbalanced[0, 1] != 0  # the twin: without the counterweight the joints are coupled


GEARED = [("[states]", '[[actuators]]\nname = "hinge"\ndrives = [50]\nrotor_inertia = 2e-5\ntorque_limit = 1\n\n[states]')]


def test_a_geared_rotor_is_reflected_as_G_squared_J(arm_copy) -> None:  # noqa: ANN001
    """A motor with gear ratio G = 50 and rotor inertia J = 2e-5: D gains G² J = 0.05 (MuJoCo's armature)."""
    spec = arm_copy("pendulum", spec=GEARED, mjcf=[('<joint name="hinge"/>', '<joint name="hinge" armature="0.05"/>'),
                                                   ('joint="hinge"/>', 'joint="hinge" gear="50"/>')])
    _, (D,) = derive(str(spec), ("D",), samples=SAMPLES)
    assert D.check is not None and D.check.passed
    m, lc, I = sympy.symbols("m lc I", real=True)
    assert sympy.nsimplify(sympy.expand(D.derived.exprs[0] - (m * lc**2 + I))) == sympy.Rational(1, 20)
    chain = Chain.from_spec(load_spec(spec))
    assert mismatch(dataclasses.replace(chain, rotors=()), str(spec), "D") > CAUGHT


@pytest.mark.parametrize("arm", ["elbow_remote", "elbow_fivebar", "elbow_fivebar_unbalanced"])
def test_composite_path_equals_spongs_sums_on_coupled_and_closed_chains(arm: str) -> None:
    """The fast D (composite rigid bodies per chain, then Cᵀ D_rows C) and P (mass moments carried down each
    chain) are the very polynomials of Spong's frame-0 sums (eqs. 7.45, 7.55) through θ = C q."""
    symbolic = SymbolicArm(Chain.from_spec(load_spec(arm)))
    assert symbolic.inertia_h == symbolic.jacobian_sum_inertia_h
    assert symbolic.link_potential_h(None) == symbolic.frame0_potential_h(None)
    assert symbolic.link_potential_h(1) == symbolic.frame0_potential_h(1)
