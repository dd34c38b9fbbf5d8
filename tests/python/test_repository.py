"""The repository's metadata files: CITATION.cff is valid Citation File Format 1.2.0 (checked against
the format's own JSON Schema, tests/data/cff/) and carries the workspace's version, and cites the
paper whose model the code implements; the wheel carries both licence texts."""

import re
from pathlib import Path

import jsonschema
import pytest
import yaml

ROOT = Path(__file__).resolve().parents[2]


def workspace_version() -> str:
    """The one version of the workspace: `[workspace.package] version` of the root Cargo.toml."""
    text = (ROOT / "Cargo.toml").read_text()
    table = text.split("[workspace.package]", 1)[1].split("\n[", 1)[0]
    return re.search(r'^version = "([^"]+)"$', table, re.M).group(1)


def citation():
    return yaml.safe_load((ROOT / "CITATION.cff").read_text())


def test_citation_is_valid_cff_1_2_0():
    schema = yaml.safe_load((ROOT / "tests/data/cff/schema-1.2.0.json").read_text())
    doc = citation()
    assert doc["cff-version"] == "1.2.0"
    jsonschema.Draft7Validator(schema, format_checker=jsonschema.FormatChecker()).validate(doc)


def test_the_schema_check_refuses_an_invalid_citation():
    schema = yaml.safe_load((ROOT / "tests/data/cff/schema-1.2.0.json").read_text())
    for broken in [
        {k: v for k, v in citation().items() if k != "authors"},
        {**citation(), "license": "MIT OR Apache-2.0"},
        {**citation(), "colour": "blue"},
    ]:
        with pytest.raises(jsonschema.ValidationError):
            jsonschema.Draft7Validator(schema).validate(broken)


def test_citation_carries_the_workspace_version_and_cites_the_paper():
    doc = citation()
    assert doc["version"] == workspace_version()
    paper = doc["references"][0]
    assert [a["family-names"] for a in paper["authors"]] == ["Hutter", "Greve"]
    assert (paper["journal"], paper["volume"], paper["issue"], paper["start"], paper["end"], paper["year"]) == (
        "Journal of Glaciology", 39, "132", 357, 372, 1993
    )
    assert paper["title"].startswith("Two-dimensional similarity solutions for finite-mass granular avalanches")


def test_the_installed_wheel_carries_both_licence_texts():
    from importlib.metadata import distribution

    dist = distribution("avalanche-simsol")
    assert dist.version == workspace_version()
    files = {Path(str(f)).name: f for f in dist.files if "licenses" in Path(str(f)).parts}
    assert set(files) == {"LICENSE-MIT", "LICENSE-APACHE"}, sorted(files)
    for name, f in files.items():
        assert Path(f.locate()).read_bytes() == (ROOT / name).read_bytes(), name
    assert dist.metadata["License-Expression"] == "MIT OR Apache-2.0"
