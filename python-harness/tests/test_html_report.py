"""report.html: written by run and compare (and study, calibrate: test_study.py, test_calibrate.py), by
``dht-harness report DIR`` for an existing folder; self-contained; bad input refused with nothing written.

Uses the stand-in FMUs of tests/mock_fmu (skipped without a C compiler).
"""

import json
import re

import numpy as np
import pytest

from dht_harness import cli
from dht_harness.report import html_report


def ramp60(tmp_path):
    f = tmp_path / "ramp60.csv"
    t = np.arange(0, 121)
    v = np.where(t <= 60, t, 120 - t).astype(float)
    f.write_text("time_s,speed_kmh\n" + "".join(f"{a},{b}\n" for a, b in zip(t, v)))
    return f


def mock(mocks, out, *extra, command="run"):
    return cli.main(["-q", command, "--plant", mocks[0], "--controller", mocks[1], "--out", str(out), *extra])


def figures(page: str):
    """The JSON figure specifications of a page."""
    specs = re.findall(r'<script type="application/json" class="figspec"[^>]*>(.*?)</script>', page, re.S)
    return [json.loads(s.replace("<\\/", "</")) for s in specs]


@pytest.fixture(scope="module")
def folders(mocks, tmp_path_factory):
    """A run and a compare of the stand-in FMUs over a 0-60-0 km/h ramp (one E-to-H switch)."""
    base = tmp_path_factory.mktemp("reports")
    cyc = ramp60(base)
    assert mock(mocks, base / "run", "--cycle", str(cyc), "--output-interval", "0.01") == 0
    assert mock(mocks, base / "cmp", "--cycle", str(cyc), "--controller", mocks[1], command="compare") == 0
    return base


@pytest.mark.parametrize("kind", ["run", "compare"])
def test_report_of_run_and_compare(folders, kind):
    folder = folders / ("run" if kind == "run" else "cmp")
    page = (folder / "report.html").read_text()
    assert f'data-report-kind="{kind}"' in page
    # self-contained: plotly.js inlined, nothing loaded from elsewhere
    assert "Plotly" in page and not re.search(r"<script[^>]+src=|<link[^>]+href=|@import", page)
    assert (folder / "report.html").stat().st_size < 8e6
    for title in ("Whole cycle", "Whole drive", "Every E-to-H event", "Provenance", "Files"):
        assert f">{title}" in page, title
    doc = json.loads(next(folder.glob("*metrics.json")).read_text())
    runs = doc["runs"] if kind == "compare" else {"MockController": doc}
    prov = doc["provenance"]
    for f in prov["fmus"].values():
        assert f["sha256"] in page
    assert html_report.esc(prov["command"]) in page
    figs = figures(page)
    # the overview of each run (drawn on load) and one figure per matched event (drawn when opened)
    n_events = len(runs[next(iter(runs))]["events"])
    assert n_events >= 1
    assert len(figs) == len(runs) + n_events
    over = figs[0]
    speed = next(t for t in over["data"] if t["name"] == "vehicle")
    assert len(speed["x"]) == len(speed["y"]) > 100 and max(speed["y"]) == pytest.approx(60, abs=3)
    assert len(over["layout"]["shapes"]) == n_events  # the events shaded
    for name in (f"{next(iter(runs))}.csv", "plots/"):
        assert f'href="{name}' in page
    assert ".dht-harness-sets.json" not in page and ".staging-" not in page


def test_report_command_rewrites_the_page(folders, capsys):
    folder = folders / "cmp"
    first = (folder / "report.html").read_text()
    (folder / "report.html").unlink()
    assert cli.main(["report", str(folder)]) == 0
    out = capsys.readouterr().out
    assert "report.html" in out and "compare" in out
    again = (folder / "report.html").read_text()
    assert figures(again) == figures(first)
    other = folders / "copy.html"
    assert cli.main(["-q", "report", str(folder), "--output", str(other)]) == 0
    assert figures(other.read_text()) == figures(first)


def test_report_sorts_tables_and_escapes_text():
    rows = [["a<b", "2"], ["c", "10"]]
    t = html_report.html_table(["name", "n"], rows, sortable=True)
    assert 'class="sortable"' in t and "a&lt;b" in t and "<b" not in t.replace("<tbody", "")
    md = "| x | y \\| z |\n| --- | ---: |\n| 1 | 2 |"
    assert html_report.md_to_html(md) == (
        "<table><thead><tr><th>x</th><th>y | z</th></tr></thead><tbody><tr><td>1</td><td>2</td></tr></tbody></table>"
    )


def _tree(folder):
    return {p.relative_to(folder): p.read_bytes() for p in folder.rglob("*") if p.is_file()}


@pytest.mark.parametrize(
    "damage, message",
    [
        ("empty", "holds no results of dht-harness"),
        ("missing", "no such folder"),
        ("truncated-compare", "metrics.json: not a complete JSON document"),
        ("truncated-run", "MockController.metrics.json: not a complete JSON document"),
        ("not-metrics", "not a dht-harness result file"),
        ("bad-csv", "MockController.csv: does not read"),
    ],
)
def test_report_of_bad_folder_exit_2_nothing_written(folders, tmp_path, capsys, damage, message):
    import shutil

    folder = tmp_path / "f"
    if damage == "empty":
        folder.mkdir()
        (folder / "notes.txt").write_text("no results here")
    elif damage == "truncated-compare":
        shutil.copytree(folders / "cmp", folder)
        text = (folder / "metrics.json").read_text()
        (folder / "metrics.json").write_text(text[: len(text) // 2])
    elif damage in ("truncated-run", "bad-csv"):
        shutil.copytree(folders / "run", folder)
        victim = folder / ("MockController.metrics.json" if damage == "truncated-run" else "MockController.csv")
        text = victim.read_text()
        victim.write_text(text[: len(text) // 3] if damage == "truncated-run" else "# only a comment\n")
    elif damage == "not-metrics":
        folder.mkdir()
        (folder / "metrics.json").write_text('{"something": 1}')
    before = _tree(folder) if folder.exists() else None
    assert cli.main(["report", str(folder)]) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err, err
    assert err.count("\n") == 1
    if before is None:
        assert not folder.exists()
    else:
        assert _tree(folder) == before  # nothing written, nothing changed (report.html kept as it was)
        assert not list(folder.glob(".report.html.*"))
