"""The report files and the terminal output: report.html well-formed, self-contained,
with its summary and a verdict on every judged row; the run summary within 100 columns."""

from __future__ import annotations

import json
import re
import shutil
import subprocess
from html.parser import HTMLParser
from pathlib import Path

import pytest

from aeroflutter.cli import main
from aeroflutter.records.comparison import ComparisonRow, Tolerance, count_verdicts
from aeroflutter.report.document import (
    ReportSection,
    comparison_json,
    comparison_table_text,
    summary_line,
    write_report,
)
from aeroflutter.report.studies import render_sections
from aeroflutter.report.terminal import WIDTH, run_summary
from aeroflutter.studies.data import tolerance
from aeroflutter.studies.plan import STUDIES, load_plan, run_study
from aeroflutter.studies.references import builtin_path

VOID = {"area", "base", "br", "col", "embed", "hr", "img", "input", "link", "meta", "source"}


class _Checker(HTMLParser):
    """Balanced non-void tags; every src/href; the verdict cell of each table row."""

    def __init__(self) -> None:
        super().__init__(convert_charrefs=True)
        self.stack: list[str] = []
        self.errors: list[str] = []
        self.links: list[str] = []
        self.ids: set[str] = set()
        self.tables: list[dict] = []
        self._cell: list[str] | None = None
        self._row: list[str] | None = None
        self.summary = ""
        self._in_summary = False

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if "id" in a:
            self.ids.add(a["id"])
        for key in ("src", "href"):
            if a.get(key) is not None:
                self.links.append(a[key])
        if tag == "p" and a.get("class") == "summary":
            self._in_summary = True
        if tag == "table":
            self.tables.append({"header": [], "rows": []})
        elif tag == "tr":
            self._row = []
        elif tag in ("td", "th"):
            self._cell = []
        if tag not in VOID:
            self.stack.append(tag)

    def handle_startendtag(self, tag, attrs):
        self.handle_starttag(tag, attrs)
        if tag not in VOID:
            self.stack.pop()

    def handle_endtag(self, tag):
        if tag in VOID:
            self.errors.append(f"end tag of void element {tag}")
            return
        if not self.stack or self.stack[-1] != tag:
            self.errors.append(f"</{tag}> closes {self.stack[-1:] or 'nothing'}")
            return
        self.stack.pop()
        if tag == "p":
            self._in_summary = False
        if tag in ("td", "th") and self._cell is not None and self._row is not None:
            self._row.append("".join(self._cell).strip())
            self._cell = None
        elif tag == "tr" and self._row is not None:
            table = self.tables[-1]
            (table["rows"] if table["header"] else table["header"]).extend(
                [self._row] if table["header"] else self._row
            )
            self._row = None

    def handle_data(self, data):
        if self._cell is not None:
            self._cell.append(data)
        if self._in_summary:
            self.summary += data


def check_html(path: Path) -> _Checker:
    checker = _Checker()
    checker.feed(path.read_text(encoding="utf-8"))
    checker.close()
    assert not checker.errors, checker.errors[:5]
    assert checker.stack == [], f"unclosed: {checker.stack}"
    for link in checker.links:
        assert not re.match(r"(?i)\s*(https?:)?//", link), f"external URL {link[:60]}"
        if link.startswith("#"):
            assert link[1:] in checker.ids, f"anchor {link} has no target"
        elif not link.startswith("data:"):
            assert (path.parent / link).is_file(), f"missing file {link}"
    return checker


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    """The report of the plan's first studies (the Theodorsen table and both sections)."""
    out = tmp_path_factory.mktemp("report")
    specs = [
        s
        for s in load_plan().studies
        if type(s) in (STUDIES["theodorsen"][0], STUDIES["section"][0])
    ]
    sections = render_sections([run_study(s) for s in specs], out)
    write_report(out, "test report", sections)
    return out, sections


def test_report_html_is_well_formed_self_contained_and_judged(report):
    out, sections = report
    checker = check_html(out / "report.html")
    rows = [r for s in sections for r in s.rows]
    n = count_verdicts(rows)
    assert n["checks"] == len(rows) > 10 and n["other"] == 0
    assert checker.summary == summary_line(rows)
    assert re.fullmatch(r"\d+ checks: \d+ within tolerance, \d+ outside", checker.summary)
    assert {"summary", "contents"} <= checker.ids
    judged = [t for t in checker.tables if "verdict" in t["header"]]
    assert judged and sum(len(t["rows"]) for t in judged) == n["checks"]
    for table in judged:
        verdict = table["header"].index("verdict")
        why = table["header"].index("why this tolerance")
        for row in table["rows"]:
            assert row[verdict] in ("within", "outside"), row
            assert row[why], row
    assert "data:image/png;base64," in (out / "report.html").read_text()
    md = (out / "report.md").read_text()
    assert md.index("## Summary") < md.index("## Contents") < md.index("Theodorsen")


def test_cross_checks_have_their_own_table(report):
    _, sections = report
    fung = next(s for s in sections if s.heading.startswith("Fung"))
    roles = {r.role for r in fung.rows}
    assert roles == {"reference", "cross-check"}
    for r in fung.rows:
        if r.role == "cross-check":
            assert r.against and r.reference != 162.0
        else:
            assert r.reference == 162.0 and not r.against


def test_comparison_json_and_terminal_table(report):
    _, sections = report
    data = json.loads(json.dumps(comparison_json(sections)))
    rows = [r for s in sections for r in s.rows]
    assert data["summary"]["checks"] == len(rows) == len(data["rows"])
    assert all(
        r["verdict"] in ("within", "outside") and r["tolerance"]["reason"] for r in data["rows"]
    )
    text = comparison_table_text(rows)
    assert max(len(line) for line in text.splitlines()) <= 100
    assert text.splitlines()[0] == summary_line(rows) and "rel. diff." in text


def test_published_rows_have_no_verdict_and_are_not_counted(tmp_path):
    rows = (
        ComparisonRow("c", "q", 1.0, None, 1.005, tolerance=Tolerance(0.01, reason="r")),
        ComparisonRow(
            "c",
            "q2",
            1.0,
            None,
            1.5,
            role="cross-check",
            against="x",
            tolerance=Tolerance(0.01, reason="r"),
        ),
        ComparisonRow("c", "table", 2.0, 2.1, None, role="published"),
    )
    assert [r.verdict for r in rows[:2]] == ["within", "outside"]
    assert count_verdicts(rows) == {"checks": 2, "within": 1, "outside": 1, "other": 0}
    write_report(tmp_path, "t", [ReportSection("s", ("p",), rows)])
    checker = check_html(tmp_path / "report.html")
    assert checker.summary == "2 checks: 1 within tolerance, 1 outside"
    published = [t for t in checker.tables if "published value" in t["header"]]
    assert len(published) == 1 and "verdict" not in published[0]["header"]
    assert "Outside tolerance" in (tmp_path / "report.md").read_text()


def test_absolute_tolerance_and_plan_entries():
    assert (
        ComparisonRow("c", "q", 162.0, None, 161.6, tolerance=Tolerance(0.5, True)).verdict
        == "within"
    )
    assert (
        ComparisonRow("c", "q", 162.0, None, 161.4, tolerance=Tolerance(0.5, True)).verdict
        == "outside"
    )
    table = (("a", (("relative", 0.01), ("reason", "why"))),)
    assert tolerance(table, "a") == Tolerance(0.01, False, "why")
    with pytest.raises(ValueError, match="lack 'b'"):
        tolerance(table, "b")
    with pytest.raises(ValueError, match="reason"):
        tolerance((("a", (("relative", 0.01),)),), "a")
    for spec in load_plan().studies:  # every tolerance of the plan is complete
        for name, _ in spec.tolerances:
            assert tolerance(spec.tolerances, name).reason


def _screenshot_browser() -> list[str] | None:
    for name in ("chromium", "chromium-browser", "google-chrome", "firefox"):
        path = shutil.which(name)
        if path:
            return [path]
    return None


def test_report_html_renders_in_a_headless_browser(report, tmp_path):
    browser = _screenshot_browser()
    if browser is None:
        pytest.skip(
            "no headless browser (chromium, chromium-browser, google-chrome, firefox) on PATH"
        )
    out, _ = report
    shot = tmp_path / "shot.png"
    url = (out / "report.html").as_uri()
    if "firefox" in browser[0]:
        command = [*browser, "--headless", "--screenshot", str(shot), url]
    else:
        command = [
            *browser,
            "--headless",
            "--disable-gpu",
            "--no-sandbox",
            f"--screenshot={shot}",
            url,
        ]
    subprocess.run(command, check=False, timeout=120, capture_output=True)
    assert shot.is_file() and shot.stat().st_size > 1000


def _summary(name: str, capsys) -> str:
    assert main(["run", str(builtin_path(f"{name}.toml"))]) == 0
    return capsys.readouterr().out


def test_run_summary_of_the_uniform_beam(capsys):
    text = _summary("uniform_beam", capsys)
    assert max(len(line) for line in text.splitlines()) <= WIDTH
    assert "hump mode" in text and "recovers at U =" in text and "torsion" in text
    assert re.search(
        r"divergence speed 52\.1\d* = 1\.04\d x the flutter speed \(4\.\d % above", text
    )
    assert "OUTSIDE" in text and "2 %" in text and "60.2" in text


def test_run_summary_of_fung_and_json_reference(capsys):
    text = _summary("fung_2dof", capsys)
    assert "flutter speed  161.76" in text and "ok (within)" in text and "162" in text
    assert main(["run", str(builtin_path("fung_2dof.toml")), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    (check,) = data["reference"]["checks"]
    assert check["verdict"] == "within" and check["tolerance"]["limit"] == 0.02


def test_run_summary_wraps_warnings_and_lists_every_onset():
    data = {
        "name": "x" * 120,
        "method": "pk",
        "flutter": [
            {
                "speed": 10.0,
                "frequency": 6.0,
                "frequency_hz": 0.95,
                "reduced_frequency": 0.1,
                "branch": 0,
                "branch_label": "mode 1 (bending 1)",
                "hump": True,
            },
            {
                "speed": 30.0,
                "frequency": 8.0,
                "frequency_hz": 1.27,
                "reduced_frequency": 0.05,
                "branch": 1,
                "branch_label": None,
                "hump": False,
            },
        ],
        "critical": None,
        "recoveries": [{"speed": 20.0, "frequency": 5.0, "branch": 0}],
        "divergence_speed": 9.0,
        "warnings": ["word " * 60],
    }
    data["critical"] = data["flutter"][0]
    text = run_summary(data)
    assert max(len(line) for line in text.splitlines()) <= WIDTH
    flat = " ".join(text.split())
    assert "recovers at U = 20" in flat and "onset: U = 30 at 1.27 Hz" in flat
    assert "below flutter: divergence comes first" in flat
    assert "no [reference]" in text and "warnings: 1" in text
