# The docs say what the code does: docs/usage.md's parameter table lists every key of
# the parameter table with its unit and default, and README's and docs' links resolve.
import re

import pytest

from conftest import ROOT

crumble = pytest.importorskip("crumble")


def usage_rows():
    rows = {}
    for line in (ROOT / "docs" / "usage.md").read_text().splitlines():
        m = re.match(r"\| `([a-z_]+\.[A-Za-z0-9_.]+)` \| ([^|]*) \| `([^`]*)` \|", line)
        if m:
            rows[m[1]] = (m[2].strip(), m[3])
    return rows


def test_usage_lists_every_parameter_with_its_unit_and_default():
    rows = usage_rows()
    table = {p["key"]: p for p in crumble.parameter_table()}
    assert sorted(rows) == sorted(table), "docs/usage.md's parameter table and `crumble params` differ in keys"
    code = {k: (p["unit"], p["default"] or "(required)") for k, p in table.items()}  # a required key has none
    wrong = [(k, rows[k], code[k]) for k in table if rows[k] != code[k]]
    assert wrong == [], "docs/usage.md disagrees with the code (doc, code): %s" % wrong


def test_relative_links_of_the_docs_resolve():
    pages = [ROOT / "README.md", ROOT / "ARCHITECTURE.md", ROOT / "CHANGELOG.md"] + sorted((ROOT / "docs").glob("*.md"))
    broken = []
    for page in pages:
        for target in re.findall(r"\]\(([^)#\s]+)(?:#[^)]*)?\)", page.read_text()):
            if re.match(r"[a-z]+:", target):
                continue  # http:, https:, mailto:
            if not (page.parent / target).exists():
                broken.append(f"{page.relative_to(ROOT)} -> {target}")
    assert broken == []
