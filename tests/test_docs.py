"""The documents cite evidence that exists: every test name they quote is a real test."""

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DOCUMENTS = [ROOT / "README.md", ROOT / "robots" / "README.md", *sorted(ROOT.glob("docs/*.md"))]


def defined_tests():
    names = set()
    for path in (ROOT / "tests").rglob("test_*.py"):
        names.update(re.findall(r"^def (test_\w+)", path.read_text(encoding="utf-8"), re.M))
    return names


def test_every_cited_test_exists():
    defined = defined_tests()
    missing = []
    for document in DOCUMENTS:
        text = document.read_text(encoding="utf-8")
        # Names may be wrapped across lines inside backticks: join "name_\n   rest".
        text = re.sub(r"_\s*\n\s*", "_", text)
        for name in set(re.findall(r"\b(test_[a-z0-9_]+)", text)):
            if name not in defined and not any((ROOT / "tests").rglob(f"{name}.py")):
                missing.append(f"{document.relative_to(ROOT)}: {name}")
    assert not missing, missing


def test_errata_cover_every_section_of_the_report_they_claim():
    errata = (ROOT / "docs" / "report-errata.md").read_text(encoding="utf-8")
    for heading in ("Model data", "Jacobian and singularities", "Newton–Euler", "Motor"):
        assert f"## {heading}" in errata
