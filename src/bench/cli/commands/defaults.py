"""The defaults and choices the commands' options show in ``--help``, without importing the library.

Registering the options must not import numpy, sympy, mujoco or rerun (``bench --help``
starts in a few hundredths of a second), so the values are repeated here from the modules
that own them; ``tests/test_cli_startup.py`` checks that each equals its owner's value.
"""

from __future__ import annotations

from bench.spec.budgets import cores

SAMPLES = 1000  # bench.validation.validate.DEFAULT_SAMPLES
SEED = 0  # bench.validation.validate.DEFAULT_SEED
TRAJECTORY = "lissajous"  # bench.recording.trajectory.DEFAULT_TRAJECTORY
TRAJECTORIES = ("lissajous", "sweep")  # bench.recording.trajectory.TRAJECTORIES
DURATION = 10.0  # bench.recording.trajectory.DEFAULT_DURATION, s
RATE = 100.0  # bench.recording.trajectory.DEFAULT_RATE, Hz
TASKS = ("circle", "line")  # bench.drives.tasks.TASKS
DRIVE_VARIANTS = ("elbow_direct", "elbow_remote", "elbow_fivebar", "elbow_fivebar_unbalanced")  # bench.drives.variants.VARIANTS
DERIVE_SAMPLES = 24  # bench.symbolic.derive.DEFAULT_SAMPLES
DERIVE_SEED = 0  # bench.symbolic.derive.DEFAULT_SEED
DERIVE_QUANTITIES = ("T", "J", "D", "c", "phi", "tau")  # bench.symbolic.derive.DEFAULT_QUANTITIES
CLAIM_SAMPLES = 200  # bench.symbolic.claims.SAMPLES
MUTATION_SAMPLES = 64  # bench.mutation.run.DEFAULT_SAMPLES
AUDIT_SAMPLES = 200  # bench.studies.audit.DEFAULT_SAMPLES
AUDIT_TOL = 1e-9  # bench.studies.audit.DEFAULT_TOL


def workers() -> int:
    """bench.validation.validate.default_workers(): one process per core this process may use."""
    return cores()


# (this module's name, the owner module, the owner's name): what the test compares
OWNERS = (
    ("SAMPLES", "bench.validation.validate", "DEFAULT_SAMPLES"),
    ("SEED", "bench.validation.validate", "DEFAULT_SEED"),
    ("TRAJECTORY", "bench.recording.trajectory", "DEFAULT_TRAJECTORY"),
    ("DURATION", "bench.recording.trajectory", "DEFAULT_DURATION"),
    ("RATE", "bench.recording.trajectory", "DEFAULT_RATE"),
    ("TASKS", "bench.drives.tasks", "TASKS"),
    ("DRIVE_VARIANTS", "bench.drives.variants", "VARIANTS"),
    ("DERIVE_SAMPLES", "bench.symbolic.derive", "DEFAULT_SAMPLES"),
    ("DERIVE_SEED", "bench.symbolic.derive", "DEFAULT_SEED"),
    ("DERIVE_QUANTITIES", "bench.symbolic.derive", "DEFAULT_QUANTITIES"),
    ("CLAIM_SAMPLES", "bench.symbolic.claims", "SAMPLES"),
    ("MUTATION_SAMPLES", "bench.mutation.run", "DEFAULT_SAMPLES"),
    ("AUDIT_SAMPLES", "bench.studies.audit", "DEFAULT_SAMPLES"),
    ("AUDIT_TOL", "bench.studies.audit", "DEFAULT_TOL"),
)
