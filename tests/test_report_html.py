"""report.html: one self-contained page (verdict first, the same tables as summary.md,
every figure embedded), checked by parsing and in a real headless Chromium."""
from __future__ import annotations

import csv
import json
import re
import shutil
import subprocess
from html import escape
from html.parser import HTMLParser
from pathlib import Path

import pytest

from conftest import CONFIGS
from pi2kcca.cli import main
from pi2kcca.tables import report_tables


@pytest.fixture(scope="module")
def report(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("html") / "results"
    assert main(["run", str(CONFIGS / "sensitivity" / "ur5_via_one_trate_0.1.yaml"), "--out", str(out), "--quiet",
                 "--workers", "1", "--seeds", "3", "--updates", "10"]) == 0
    return out


class Images(HTMLParser):
    def __init__(self) -> None:
        super().__init__()
        self.sources: list[str] = []
        self.links: list[str] = []

    def handle_starttag(self, tag, attrs):
        attributes = dict(attrs)
        if tag == "img":
            self.sources.append(attributes.get("src", ""))
        for key in ("href", "src"):
            if key in attributes and tag != "img":
                self.links.append(attributes[key])


def test_page_is_self_contained_with_every_figure_embedded(report):
    page = (report / "report.html").read_text()
    parser = Images()
    parser.feed(page)
    figures = sorted(p.name for p in (report / "plots").glob("*.png"))
    assert len(parser.sources) == len(figures) == 5
    assert all(src.startswith("data:image/png;base64,") for src in parser.sources)
    assert parser.links == []
    assert not re.search(r"https?://", page)


def test_verdict_comes_first_and_tables_match_summary_md(report):
    page = (report / "report.html").read_text()
    markdown = (report / "summary.md").read_text()
    summary = json.loads((report / "summary.json").read_text())
    assert page.index(escape(summary["verdict"])) < page.index("<table")
    for note in summary["convergence"]:
        assert escape(note) in page and note in markdown
    tables = report_tables(summary)
    assert len(tables) >= 4 and page.count("<table>") == len(tables)
    for table in tables:
        assert escape(table.title) in page and f"## {table.title}" in markdown
        for row in table.rows:
            assert "".join(f"<td>{escape(cell)}</td>" for cell in row) in page
            assert "| " + " | ".join(row) + " |" in markdown


# Injected into a copy of the page: records every error (scripts and failed resources)
# and, once loaded, writes how many images there are and which did not decode.
CHECKER = """<script>
window.__errors = [];
window.addEventListener('error', e => window.__errors.push(String(e.message || (e.target && e.target.src))), true);
window.addEventListener('load', () => {
  const images = [...document.images];
  const result = document.createElement('pre');
  result.id = 'pi2kcca-check';
  result.textContent = JSON.stringify({
    images: images.length,
    undisplayed: images.filter(i => !(i.complete && i.naturalWidth > 0 && i.getBoundingClientRect().width > 0))
                       .map(i => i.alt),
    errors: window.__errors,
    fetched: performance.getEntriesByType('resource').map(r => r.name)});
  document.body.appendChild(result);
});
</script>"""


def test_page_displays_every_figure_in_headless_chromium(report, tmp_path):
    browser = shutil.which("chromium") or shutil.which("chromium-browser")
    if browser is None:
        pytest.skip("no Chromium on PATH: install the Debian package `chromium` (scripts/setup.sh does)")
    page = (report / "report.html").read_text()
    checked = tmp_path / "checked.html"
    checked.write_text(page.replace("<head>", "<head>" + CHECKER, 1))
    command = [browser, "--headless=new", "--no-sandbox", "--disable-gpu", "--no-first-run",
               f"--user-data-dir={tmp_path / 'profile'}", "--enable-logging=stderr", "--v=0",
               "--window-size=1366,900", "--virtual-time-budget=10000", "--dump-dom", checked.as_uri()]
    done = subprocess.run(command, capture_output=True, text=True, timeout=180)
    found = re.search(r'<pre id="pi2kcca-check">(.*?)</pre>', done.stdout, flags=re.DOTALL)
    assert found, f"Chromium gave no result (exit {done.returncode}): {done.stderr[-2000:]}"
    result = json.loads(found.group(1).replace("&quot;", '"').replace("&amp;", "&"))
    assert result["images"] == 5 and result["undisplayed"] == []
    assert result["errors"] == [] and result["fetched"] == []
    console = [line for line in done.stderr.splitlines() if ":CONSOLE" in line]
    assert console == [], console


def test_console_says_how_often_the_guidance_acted(report, capsys):
    assert main(["report", str(report)]) == 0
    out = capsys.readouterr().out
    modes = [row["mode"] for path in sorted((report / "runs" / "pi2-kcca").glob("seed_*/history.csv"))
             for row in csv.DictReader(path.open()) if row["mode"]]
    assert f"PI²-KCCA recorded in {modes.count('record')} update" in out
    assert f"guided {modes.count('guided')} update" in out and f"of {len(modes)} (3 runs × 10 updates)" in out


def test_the_demo_runs_the_scara_experiment_and_one_in_which_the_guidance_acts(tmp_path):
    makefile = (CONFIGS.parent / "Makefile").read_text()
    demo_configs = re.search(r"^DEMO_CONFIGS \?= (.+)$", makefile, flags=re.MULTILINE).group(1).split()
    assert demo_configs[0] == "configs/scara_via_one.yaml"
    acted = {}
    for config in demo_configs:
        out = tmp_path / Path(config).stem
        assert main(["run", str(CONFIGS.parent / config), "--out", str(out), "--quiet", "--workers", "1",
                     "--seeds", "3", "--methods", "pi2-kcca"]) == 0
        guidance = json.loads((out / "summary.json").read_text())["per_method"]["pi2-kcca"]["guidance"]
        acted[config] = guidance["recorded_updates"] > 0 and guidance["guided_updates"] > 0
    assert any(acted.values()), acted
