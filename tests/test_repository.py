"""The repository's own references: design-note citations point at sections that exist,
nothing points outside the repository, and the declared license is there."""
from __future__ import annotations

import re
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
CITATION = re.compile(r"docs/design\.md §(\d+)")


def tracked_files() -> list[Path]:
    try:
        listing = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True, check=True)
    except (OSError, subprocess.CalledProcessError):
        pytest.skip("not a git checkout: cannot list the tracked files")
    return [ROOT / name for name in listing.stdout.splitlines() if (ROOT / name).is_file()]


def texts() -> dict[Path, str]:
    found = {}
    for path in tracked_files():
        try:
            found[path] = path.read_text(encoding="utf-8")
        except UnicodeDecodeError:
            continue
    return found


def design_sections() -> set[int]:
    text = (ROOT / "docs" / "design.md").read_text(encoding="utf-8")
    return {int(n) for n in re.findall(r"^## §(\d+) ", text, flags=re.MULTILINE)}


def test_design_notes_have_the_sections_the_code_cites():
    sections = design_sections()
    assert {1, 2, 3, 4, 5, 6} <= sections
    cited = {(path.relative_to(ROOT).as_posix(), int(n))
             for path, text in texts().items() for n in CITATION.findall(text)}
    assert cited, "no file cites docs/design.md"
    missing = sorted((name, n) for name, n in cited if n not in sections)
    assert not missing, f"citations of sections that docs/design.md lacks: {missing}"


def test_nothing_points_outside_the_repository():
    this_file = Path(__file__).resolve()
    outside = ("DESIGN.md", "DESIGN §", "DESIGN notes", "../shared")
    offenders = sorted(path.relative_to(ROOT).as_posix() for path, text in texts().items()
                       if path != this_file and any(mark in text for mark in outside))
    assert not offenders, f"references to design notes outside the repository in {offenders}"


def test_license_is_the_one_pyproject_declares():
    declared = re.search(r'license = \{ text = "([^"]+)" \}', (ROOT / "pyproject.toml").read_text()).group(1)
    assert declared == "BSD-3-Clause"
    license_text = (ROOT / "LICENSE").read_text()
    assert license_text.startswith("BSD 3-Clause License")
    assert "Neither the name of the copyright holder" in license_text  # the third clause
