"""Every file a model is made of, checked before MuJoCo or dm_control opens any of them.

An MJCF names other files: ``<include file=...>`` (and ``<model file=...>``), MJCF themselves, and
assets (meshes, textures, height fields, skins: ``file`` attributes, under the ``<compiler>``'s
``meshdir``/``texturedir``/``assetdir``); a URDF names meshes (``<mesh filename=...>``, found by MuJoCo
by their base name under ``meshdir``). Each place MuJoCo may look for a named file is checked:

* an included file is read through :func:`bench.engine.model_xml.parse_xml` (hardened, size-limited, no
  DOCTYPE), and its own includes and assets in turn; includes are bounded in depth and in number, and
  a file that includes itself (directly or not) is bad input;
* an asset that exists must be a regular file (a FIFO, a device or a socket is refused from its
  ``stat``, naming the file that names it) within ``MAX_ASSET_BYTES``; an absent one is left to
  the loader, which tolerates absent meshes.

MuJoCo resolves a file named in an included file against the main model's folder, then against the
including file's: both candidates are checked.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path, PurePosixPath

from bench.engine.model_xml import parse_xml
from bench.spec.errors import BenchInputError
from bench.spec.files import special_kind

MAX_INCLUDE_DEPTH = 8
MAX_XML_FILES = 256  # the model and the files it includes
MAX_ASSETS = 10_000
MAX_ASSET_BYTES = 256 << 20  # one mesh, texture or height field
XML_TAGS = ("include", "model")  # elements whose file is MJCF
_ASSET_DIRS = {"mesh": "meshdir", "skin": "meshdir", "texture": "texturedir", "hfield": "assetdir"}


@dataclass
class ModelSources:
    """A model's XML files (the model first, then its includes, in document order) and its asset files
    (absent ones included: they are the loader's to judge), as MuJoCo would look for them."""

    xml: list[Path] = field(default_factory=list)
    assets: list[Path] = field(default_factory=list)

    def files(self) -> list[Path]:
        """The XML files, then the assets, each once."""
        return list(dict.fromkeys([*self.xml, *self.assets]))


def _named(element: object) -> list[tuple[str, str]]:
    """(attribute, file name) pairs an element names: ``file`` and a cube texture's ``fileup`` & co, or
    a URDF mesh's ``filename``."""
    return [(key, value) for key, value in element.attrib.items()  # type: ignore[attr-defined]
            if key.startswith("file") and value.strip()]


def _candidates(name: str, folders: list[str], bases: list[Path], strip: bool) -> list[Path]:
    """Where MuJoCo may look for ``name``: under each base folder and each of the compiler's folders."""
    pure = PurePosixPath(name.removeprefix("package://").removeprefix("file://"))
    names = [pure.name] if strip else [str(pure)]
    if pure.is_absolute() and not strip:
        return [Path(pure)]
    paths = [base / folder / n for base in bases for folder in (folders or [""]) for n in names]
    return list(dict.fromkeys(paths))


class _Walk:
    """One model's walk: its XML files first (includes, and the compiler's folders they set), then its assets."""

    def __init__(self, model: Path) -> None:
        self.main_dir = model.parent
        self.sources = ModelSources()
        self.roots: list[tuple[Path, object]] = []  # (file, root element), in document order
        self.folders: dict[str, list[str]] = {"meshdir": [], "texturedir": [], "assetdir": []}

    def xml_file(self, path: Path, chain: tuple[Path, ...]) -> None:
        resolved = path.resolve()
        if resolved in {p.resolve() for p in chain}:
            raise BenchInputError(chain[-1], f"includes {path.name}, which includes it again (an include cycle)")
        if resolved in self.sources.xml:
            return
        if len(chain) > MAX_INCLUDE_DEPTH:
            raise BenchInputError(chain[0], f"includes nested over {MAX_INCLUDE_DEPTH} deep (at {path})")
        if len(self.sources.xml) >= MAX_XML_FILES:
            raise BenchInputError(chain[0], f"includes over {MAX_XML_FILES} files")
        root = parse_xml(path, "model file")
        self.sources.xml.append(resolved)
        self.roots.append((path, root))
        for compiler in root.iter("compiler"):
            for key, folders in self.folders.items():
                if compiler.get(key):
                    folders.append(compiler.get(key))
        bases = list(dict.fromkeys([self.main_dir, path.parent]))
        for element in root.iter(*XML_TAGS):
            for attribute, name in _named(element):
                for found in _candidates(name, [], bases, False):
                    self._refuse_special(found, path, element.tag, attribute, name, "an MJCF file")
                    if found.exists():
                        self.xml_file(found, chain + (path,))

    def assets(self) -> None:
        strip = self.roots[0][1].tag == "robot" or any(  # type: ignore[attr-defined]
            c.get("strippath") == "true" for _, root in self.roots for c in root.iter("compiler"))  # type: ignore[attr-defined]
        for owner, root in self.roots:
            bases = list(dict.fromkeys([self.main_dir, owner.parent]))
            for element in root.iter():  # type: ignore[attr-defined]
                if not isinstance(element.tag, str) or element.tag in XML_TAGS:
                    continue
                folder = _ASSET_DIRS.get(element.tag, "assetdir")
                folders = self.folders[folder] + ([] if folder == "assetdir" else self.folders["assetdir"])
                for attribute, name in _named(element):
                    for path in _candidates(name, folders, bases, strip):
                        self.asset(path, owner, element.tag, attribute, name)

    def asset(self, path: Path, owner: Path, tag: str, attribute: str, name: str) -> None:
        if len(self.sources.assets) >= MAX_ASSETS:
            raise BenchInputError(owner, f"names over {MAX_ASSETS} asset files")
        self._refuse_special(path, owner, tag, attribute, name, "an asset file")
        try:
            size = path.stat().st_size if path.is_file() else 0
        except OSError:
            size = 0
        if size > MAX_ASSET_BYTES:
            raise BenchInputError(owner, f"<{tag} {attribute}={name!r}>: {path} is over {MAX_ASSET_BYTES >> 20} MiB: "
                                         f"too large for a model's asset")
        self.sources.assets.append(path.resolve() if path.exists() else path)

    @staticmethod
    def _refuse_special(path: Path, owner: Path, tag: str, attribute: str, name: str, what: str) -> None:
        if (kind := special_kind(path)) is not None:
            raise BenchInputError(owner, f"<{tag} {attribute}={name!r}>: {path} is {kind}, not a regular file: "
                                         f"expected {what}")


def model_sources(model: Path) -> ModelSources:
    """Check a model file, its includes and its assets (see the module docstring); the files found.

    Raises:
        BenchInputError: a file is not a regular file, too large, not well-formed XML or has a DOCTYPE; the
            includes nest too deep, are too many, or form a cycle.
    """
    walk = _Walk(model)
    walk.xml_file(model, ())
    walk.assets()
    return walk.sources
