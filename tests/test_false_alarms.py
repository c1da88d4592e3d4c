"""No false alarms: every correct arm passes at many sampled states, including edge states.

The CI version samples 16 384 states per arm (8 chunks); the full 10^6-state
sweep is ``scripts/false_alarm_sweep.py`` (figures in docs/explanation/mutation-suite.md).
"""

from __future__ import annotations

import numpy as np
import pytest

import bench
from bench.spec.robot_spec import available_arms, load_spec
from bench.validation.sampling import CHUNK, EDGE_EVERY, NEAR, named_states, sample_chunks

ARMS = available_arms()
CI_SAMPLES = 8 * CHUNK


@pytest.mark.parametrize("arm", ARMS)
def test_correct_arm_passes_every_check_over_many_states(arm: str) -> None:
    report = bench.validate(arm, samples=CI_SAMPLES, seed=1)
    assert report.passed, report.failures()
    assert all(c.n == CI_SAMPLES + len(load_spec(arm).states) + 1 for c in report.robots[0].checks)


@pytest.mark.parametrize("arm", ARMS)
def test_sampler_visits_joint_limits_and_named_states(arm: str) -> None:
    spec = load_spec(arm)
    lo, hi = np.array([row.q_range for row in spec.dh]).T
    named = np.array(list(named_states(spec).values()))
    random_chunks = list(sample_chunks(spec, 2 * CHUNK, seed=3))[1:]
    for states in random_chunks:
        q = states.q
        assert np.all((q >= lo) & (q <= hi))
        rows = np.arange(len(q))
        at_limit = q[rows % EDGE_EVERY == 3]
        near_limit = (at_limit - lo <= NEAR) | (hi - at_limit <= NEAR)
        assert near_limit.any(axis=1).all()
        assert spec.n == 1 or not near_limit.all()  # a random subset of the coordinates, not always all of them
        at_named = q[rows % EDGE_EVERY == 7]
        close = np.abs(at_named[:, None, :] - named[None]) <= NEAR  # (rows, named states, n)
        assert close.any(axis=2).any(axis=1).all()
        uniform = q[rows % EDGE_EVERY == 0]
        assert not ((uniform - lo <= NEAR) | (hi - uniform <= NEAR)).any()
    again = list(sample_chunks(spec, 2 * CHUNK, seed=3))[1:]
    assert all(np.array_equal(a.q, b.q) and np.array_equal(a.tau, b.tau) for a, b in zip(random_chunks, again))


def test_sampler_covers_the_elbow_singular_families() -> None:
    """sin q2 = 0 (stretched, folded) with q1 anywhere: the neighbourhood of the family, not of one point."""
    spec = load_spec("elbow_direct")
    q = np.concatenate([s.q for s in list(sample_chunks(spec, 4 * CHUNK, seed=0))[1:]])
    singular = q[np.abs(np.sin(q[:, 1])) <= NEAR]
    assert len(singular) > 100
    assert np.ptp(singular[:, 0]) > 6  # q1 spread over (−π, π)
    assert np.any(np.abs(singular[:, 1]) <= NEAR) and np.any(np.abs(np.abs(singular[:, 1]) - np.pi) <= NEAR)
