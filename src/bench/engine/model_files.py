"""What a model file is, told before MuJoCo reads it: MJCF (root ``<mujoco>``) or URDF (root ``<robot>``).

Model files are untrusted input: they are parsed by one hardened path (:mod:`bench.engine.model_xml`),
which refuses a DOCTYPE, and their includes and assets are checked (:mod:`bench.engine.model_sources`)
before MuJoCo reads them. Standard library only at import (the command line imports it; lxml is
imported when a file is parsed).
"""

from __future__ import annotations

from pathlib import Path

from bench.spec.errors import BenchInputError
from bench.spec.files import refuse_special, special_kind

HEAD_BYTES = 1 << 12
ROOTS = {"mujoco": "MJCF", "robot": "URDF"}  # root element -> the model's kind, as messages name it


def read_head(path: Path) -> bytes | None:
    """The first 4 KiB of a file (a UTF-8 byte-order mark dropped), to tell a TOML spec from XML by its first
    character (never to read the XML); None if it cannot be read (or is a FIFO, a device or a socket: never opened)."""
    if special_kind(path) is not None:
        return None
    try:
        with path.open("rb") as f:
            return f.read(HEAD_BYTES).removeprefix(b"\xef\xbb\xbf")
    except OSError:
        return None


def root_element(path: Path) -> str | None:
    """The name of a file's root element, parsed hardened (:func:`bench.engine.model_xml.root_tag`), or None."""
    from bench.engine.model_xml import root_tag

    return root_tag(path)


def model_word(path: Path) -> str:
    """What messages call a model file: ``URDF`` (root ``<robot>``, or an unreadable ``.urdf``), else ``MJCF``."""
    root = root_element(path)
    if root is None:
        return "URDF" if path.suffix.lower() == ".urdf" else "MJCF"
    return ROOTS.get(root, "MJCF")


def body_word(path: Path) -> str:
    """What messages call a model's body: ``URDF link`` or ``MJCF body``."""
    return "URDF link" if model_word(path) == "URDF" else "MJCF body"


def is_urdf(path: Path) -> bool:
    """Whether a model file is a URDF (its root element is ``<robot>``)."""
    return model_word(path) == "URDF"


def require_file(path: Path, kind: str | None = None) -> None:
    """Bad input unless ``path`` is a file: a folder is said to be one, a FIFO or device too (never opened),
    else ``KIND file not found``."""
    refuse_special(path, f"{kind or 'model'} file")
    if path.is_dir():
        raise BenchInputError(path, "is a folder, not a model file")
    if not path.is_file():
        raise BenchInputError(path, f"{kind or model_word(path)} file not found")


def require_model(path: Path) -> None:
    """Bad input unless ``path`` is a model file MuJoCo may be handed: a regular file, well-formed XML without
    a DOCTYPE, whose root element is ``<mujoco>`` or ``<robot>``, and whose includes and assets pass
    :func:`bench.engine.model_sources.model_sources`. Checked before MuJoCo or dm_control reads a byte of it."""
    from bench.engine.model_sources import model_sources
    from bench.engine.model_xml import parse_xml

    require_file(path)
    root = parse_xml(path).tag
    if root not in ROOTS:
        raise BenchInputError(path, f"root element <{root}>: expected <mujoco> (MJCF) or <robot> (URDF)")
    model_sources(path)
