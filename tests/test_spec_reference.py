"""The spec reference (docs/spec.md) cannot drift from the parser: one schema feeds both.

Three checks, each with its broken twin:

- the committed docs/spec.md equals its regeneration from the schema (a key added to the schema
  only changes the generated text);
- the keys the parser reads, over every shipped spec, are exactly the keys the schema lists
  (a key read by the parser only, or listed by the schema only, shows up as a difference);
- the worked example of "Placing the frame sites" validates, and a wrong sign in it does not.
"""

from __future__ import annotations

import dataclasses
import tomllib
from pathlib import Path
from types import SimpleNamespace

import pytest
from arm_edits import DATA_DIR, edit, run_cli, run_json

from bench.spec import files, reference, robot_spec, schema
from bench.spec.robot_spec import MODELS_DIR, load_spec
from bench.studies import singularities

DOC = Path(__file__).resolve().parents[1] / "docs" / "spec.md"
EXAMPLE = DATA_DIR / "frame_sites.toml"
# the third-party fixtures exercise the mapping keys for models without sites (frames, tool_frame, locked, ignored)
SPECS = [*sorted(MODELS_DIR.glob("*.toml")), EXAMPLE, DATA_DIR / "menagerie_ur5" / "ur5.toml", DATA_DIR / "urdf_ur5" / "ur5.toml"]


class _Recording(dict):
    """A TOML table that notes every key looked up in it as (schema path, key)."""

    def __init__(self, data: dict, path: str, reads: set[tuple[str, str]]) -> None:
        super().__init__(data)
        self.path, self.reads = path, reads

    def _note(self, key: object) -> None:
        self.reads.add((self.path, str(key)))

    def get(self, key, default=None):  # type: ignore[no-untyped-def, override]
        self._note(key)
        return super().get(key, default)

    def __getitem__(self, key):  # type: ignore[no-untyped-def]
        self._note(key)
        return super().__getitem__(key)

    def __contains__(self, key: object) -> bool:
        self._note(key)
        return super().__contains__(key)

    def pop(self, key, *default):  # type: ignore[no-untyped-def, override]
        self._note(key)
        return super().pop(key, *default)


def _track(raw: dict, reads: set[tuple[str, str]], table: schema.Table) -> _Recording:
    out = _Recording({}, table.path, reads)
    inner = {c.name: c for c in schema.children(table)}
    for key, value in dict.items(raw):
        child = inner.get(key)
        if child is not None and child.array and isinstance(value, list):
            value = [_track(v, reads, child) if isinstance(v, dict) else v for v in value]
        elif child is not None and isinstance(value, dict):
            value = _track(value, reads, child)
        dict.__setitem__(out, key, value)
    return out


def parser_reads(specs: list[Path]) -> set[tuple[str, str]]:
    """Every (table, key) that the spec parser and ``bench singularities`` look up, over ``specs``."""
    reads: set[tuple[str, str]] = set()
    tracking = SimpleNamespace(loads=lambda text: _track(tomllib.loads(text), reads, schema.TABLES[""]),
                               TOMLDecodeError=tomllib.TOMLDecodeError)
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(files, "tomllib", tracking)  # the TOML reader of specs (bench.spec.files.parse_toml)
        patch.setattr(robot_spec, "tomllib", tracking)
        patch.setattr(singularities, "tomllib", tracking)
        for path in specs:
            spec = load_spec(path)
            if "singularities" in tomllib.loads(path.read_text()):
                singularities.load_singularities(spec)
    return reads


def schema_keys() -> set[tuple[str, str]]:
    """Every (table, key or child table) the schema lists, free tables aside."""
    return {(t.path, name) for t in schema.SCHEMA if not t.free for name in schema.names(t)}


def drift() -> dict[str, set[tuple[str, str]]]:
    """What the parser reads and the schema does not list, and the other way round."""
    reads = {r for r in parser_reads(SPECS) if not schema.TABLES[r[0]].free}
    return {"read, not in the schema": reads - schema_keys(), "in the schema, never read": schema_keys() - reads}


def test_the_committed_reference_is_generated_from_the_schema() -> None:
    text = DOC.read_text()
    assert sorted(reference.blocks(text)) == sorted(t.path for t in schema.SCHEMA), "a table without its block"
    assert reference.regenerate(text) == text, "docs/spec.md is out of date: python scripts/spec_reference.py"
    for table in schema.SCHEMA:
        assert all(f"| `{k.name}` |" in reference.render(table) for k in table.keys)


def test_the_parser_reads_exactly_the_keys_of_the_schema() -> None:
    assert drift() == {"read, not in the schema": set(), "in the schema, never read": set()}


def _with_key_on_bodies(key: schema.Key) -> tuple[schema.Table, ...]:
    return tuple(dataclasses.replace(t, keys=(*t.keys, key)) if t.path == "bodies" else t for t in schema.SCHEMA)


def test_broken_twin_a_key_in_the_schema_only_is_caught(monkeypatch: pytest.MonkeyPatch) -> None:
    """Document ``colour`` without the parser reading it: both checks above fail."""
    patched = _with_key_on_bodies(schema.Key("colour", "string", '""', "", "the body's colour"))
    monkeypatch.setattr(schema, "SCHEMA", patched)
    monkeypatch.setattr(schema, "TABLES", {t.path: t for t in patched})
    text = DOC.read_text()
    assert reference.regenerate(text) != text
    assert drift() == {"read, not in the schema": set(), "in the schema, never read": {("bodies", "colour")}}


def test_broken_twin_a_key_in_the_parser_only_is_caught(monkeypatch: pytest.MonkeyPatch, tmp_path: Path,
                                                        capsys: pytest.CaptureFixture[str]) -> None:
    """Read ``colour`` without documenting it: the drift check names it, and no spec can use it."""
    original = robot_spec._Parser.parse_body

    def parse_body(self, body, i, n):  # type: ignore[no-untyped-def]
        body.get("colour")
        return original(self, body, i, n)

    monkeypatch.setattr(robot_spec._Parser, "parse_body", parse_body)
    assert drift() == {"read, not in the schema": {("bodies", "colour")}, "in the schema, never read": set()}
    spec = tmp_path / "frame_sites.toml"
    spec.write_text(EXAMPLE.read_text().replace("frame = 2\n", 'frame = 2\ncolour = "red"\n'))
    (tmp_path / "frame_sites.xml").write_text((DATA_DIR / "frame_sites.xml").read_text())
    code, _, err = run_cli(capsys, "validate", str(spec), "--samples", "2")
    assert code == 2 and "unknown key 'colour' in [[bodies]] entry 2" in err, err


def test_the_frame_site_example_validates(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = run_cli(capsys, "validate", str(EXAMPLE), "--samples", "20")
    assert code == 0, out + err


def test_a_wrong_sign_in_the_frame_site_example_fails_the_pose_check(tmp_path: Path,
                                                                      capsys: pytest.CaptureFixture[str]) -> None:
    """The twin: frame 2's site written for α = −π/2 instead of π/2."""
    spec = tmp_path / "frame_sites.toml"
    spec.write_text(EXAMPLE.read_text())
    mjcf = tmp_path / "frame_sites.xml"
    mjcf.write_text((DATA_DIR / "frame_sites.xml").read_text())
    edit(mjcf, {'<site name="frame2" pos="0.2 0 0.05" xyaxes="1 0 0 0 0 1"/>':
                '<site name="frame2" pos="0.2 0 0.05" xyaxes="1 0 0 0 0 -1"/>'})
    code, report = run_json(capsys, "validate", str(spec), "--samples", "4")
    assert code == 1
    failing = {c["quantity"] for c in report["robots"][0]["checks"] if not c["passed"]}
    assert "pose" in failing, failing
