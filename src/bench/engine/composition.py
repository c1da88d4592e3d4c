"""Composing an MJCF model from several files with dm_control (``site.attach``).

A spec's ``[mapping].attach`` lists MJCF files to attach, in order, at named sites
of the main model (e.g. a spherical wrist onto an arm at the wrist centre). The
attached model's names get its model name as prefix (``wrist/roll``). The
composition is compiled by MuJoCo from dm_control's XML (floats written with
17 significant digits, so nothing is rounded away).
"""

from __future__ import annotations

import os
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "disable")  # dm_control must not look for a display

import mujoco  # noqa: E402
from dm_control import mjcf  # noqa: E402

from bench.engine.model_files import require_model  # noqa: E402
from bench.engine.model_loading import mujoco_message  # noqa: E402
from bench.spec.errors import BenchInputError  # noqa: E402


def _parse(path: Path) -> mjcf.RootElement:
    require_model(path)  # hardened XML, includes and assets checked: before dm_control reads a byte of them
    try:
        return mjcf.from_path(str(path))
    except Exception as exc:  # dm_control raises many kinds for a malformed file
        raise BenchInputError(path, f"MJCF does not parse: {mujoco_message(exc, type(exc).__name__)}") from None


def compose(main: Path, attachments: tuple[tuple[str, Path], ...]) -> mjcf.RootElement:
    """The main model with each (site, file) attached at that site, in order."""
    root = _parse(main)
    for site_name, path in attachments:
        site = root.find("site", site_name)
        if site is None:
            raise BenchInputError(main, f"site {site_name!r} to attach {path.name} at is not in the MJCF")
        site.attach(_parse(path))
    return root


def compile_composed(main: Path, attachments: tuple[tuple[str, Path], ...]) -> mujoco.MjModel:
    """Compile the composition of :func:`compose` into an ``MjModel``."""
    root = compose(main, attachments)
    try:
        return mujoco.MjModel.from_xml_string(root.to_xml_string(), root.get_assets())
    except ValueError as exc:
        raise BenchInputError(main, f"composed MJCF does not compile: {mujoco_message(exc, 'compile error')}") from None
