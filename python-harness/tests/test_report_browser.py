"""report.html in a real browser: headless Chromium opens the report of a small run, compare, study and
calibration, and finds no console error, the tables, every figure drawn at a non-zero size and a
screenshot that is not blank.

Needs Debian's chromium and chromium-driver (.ci/run installs them; scripts/system-packages.sh names
them when missing) and selenium (the test extras). Without Chromium the tests skip with that message,
except where CI or DHT_REQUIRE_BROWSER is set: there they fail. DHT_SCREENSHOTS=DIR writes the
screenshots there as report-<kind>.png (the README's docs/img/ figures: scripts/readme-figures.sh).

The run and compare use the stand-in FMUs (tests/mock_fmu); the study and the calibration the FMUs in
dist/ (skipped when absent, failed with DHT_REQUIRE_FMUS=1).
"""

import os
from pathlib import Path

import numpy as np
import pytest

import _browser
from _helpers import ROOT, require_fmus
from dht_harness import cli

#: where the screenshots go (DHT_SCREENSHOTS, relative to the folder pytest started in), else the test's folder
SHOTS = os.path.abspath(os.environ["DHT_SCREENSHOTS"]) if os.environ.get("DHT_SCREENSHOTS") else None
#: a screenshot whose pixel values spread less than this is blank (a white page: 0; a report: about 0.2)
BLANK_STD = 0.05


def _need_browser():
    if _browser.find_browser() is not None:
        try:
            import selenium  # noqa: F401
        except ImportError:
            msg = "selenium is not installed: pip install './python-harness[test]'"
        else:
            return
    else:
        msg = "chromium and chromedriver not found (Debian: apt-get install chromium chromium-driver)"
    if os.environ.get("CI") or os.environ.get("DHT_REQUIRE_BROWSER"):
        pytest.fail(f"{msg}; the browser test is required here (CI / DHT_REQUIRE_BROWSER set)")
    pytest.skip(msg)


@pytest.fixture(scope="module")
def browser():
    _need_browser()
    drv = _browser.driver(1400, 1000)
    yield drv
    drv.quit()


def ramp60(folder: Path) -> Path:
    f = folder / "ramp60.csv"
    t = np.arange(0, 121)
    v = np.where(t <= 60, t, 120 - t).astype(float)
    f.write_text("time_s,speed_kmh\n" + "".join(f"{a},{b}\n" for a, b in zip(t, v)))
    return f


def _study_spec(folder: Path, dist: Path) -> Path:
    spec = folder / "mini-morris.toml"
    spec.write_text(
        f'name = "mini-morris"\nplant = "{dist / "DhtPlant.fmu"}"\ncontrollers = ["baseline", "coordinated"]\n'
        'engine = "fmpy"\n[[scenarios]]\nname = "paper-event"\nwindow = "590:620"\n'
        '[samples]\nmethod = "morris"\nn = 2\nseed = 1\n[samples.parameters]\n'
        '"plant.m" = { min = 1750.0, max = 2050.0 }\n"plant.mu_d" = { factor = [0.9, 1.1] }\n'
    )
    return spec


def make(kind: str, mocks, base: Path) -> Path:
    """A small result folder of the kind (its report.html written by the command)."""
    out = base / kind
    q = ["-q"]
    if kind == "run":
        rc = cli.main(
            q + ["run", "--plant", mocks[0], "--controller", mocks[1], "--cycle", str(ramp60(base)), "--out", str(out)]
        )
    elif kind == "compare":
        rc = cli.main(
            q
            + ["compare", "--plant", mocks[0], "--controller", mocks[1], "--controller", mocks[1]]
            + ["--cycle", str(ramp60(base)), "--out", str(out)]
        )
    elif kind == "study":
        dist = require_fmus()
        rc = cli.main(
            q
            + [
                "study",
                str(_study_spec(base, dist)),
                "--out",
                str(out),
                "--workers",
                "2",
                "--dashboard-address",
                "127.0.0.1:0",
            ]
        )
    else:
        require_fmus()
        tiny = ROOT / "studies" / "calibrate-tiny.toml"
        rc = cli.main(
            q
            + [
                "calibrate",
                str(tiny),
                "--out",
                str(out),
                "--workers",
                "2",
                "--dashboard-address",
                "127.0.0.1:0",
                "--engine",
                "fmpy",
            ]
        )
    assert rc == 0
    return out


@pytest.mark.parametrize("kind", ["run", "compare", "study", "calibrate"])
def test_report_in_chromium(browser, mocks, tmp_path, monkeypatch, kind):
    monkeypatch.chdir(tmp_path)
    folder = make(kind, mocks, tmp_path)
    seen = _browser.open_report(browser, str(folder / "report.html"))
    assert seen["kind"] == kind
    assert not seen["errors"], seen["errors"]
    assert seen["tables"] >= 2
    assert seen["figures"] >= 1 and seen["drawn"] == seen["figures"], seen
    assert seen["plots"] and all(w > 100 and h > 100 for w, h in seen["plots"]), seen["plots"]
    # the first figure in view for the screenshot
    browser.execute_script("var p=document.querySelector('div.plot');p.scrollIntoView();window.scrollBy(0,-90);")
    path = str(Path(SHOTS or tmp_path) / f"report-{kind}.png")
    png = _browser.screenshot(browser, path)
    assert _browser.pixel_std(png) > BLANK_STD, "the screenshot is blank"
    # a blank page for comparison: the threshold separates them
    browser.get("about:blank")
    assert _browser.pixel_std(_browser.screenshot(browser)) < BLANK_STD


def test_sortable_table_sorts_in_chromium(browser, tmp_path):
    from selenium.webdriver.common.by import By

    from dht_harness.report import html_report

    page = html_report.Page("sort", "test", None)
    page.section("t", html_report.html_table(["name", "n"], [["b", "10"], ["a", "9"], ["c", "-1"]], sortable=True))
    f = tmp_path / "sort.html"
    f.write_text(page.render())
    browser.get(f.as_uri())
    th = browser.find_elements(By.CSS_SELECTOR, "table.sortable th")[1]
    col = lambda: [td.text for td in browser.find_elements(By.CSS_SELECTOR, "tbody td:nth-child(2)")]  # noqa: E731
    th.click()
    assert col() == ["-1", "9", "10"]  # numbers as numbers
    th.click()
    assert col() == ["10", "9", "-1"]
    assert not [e for e in browser.get_log("browser") if e["level"] == "SEVERE"]


def test_no_browser_skips_outside_ci_only(monkeypatch):
    monkeypatch.setattr(_browser, "find_browser", lambda: None)
    monkeypatch.delenv("CI", raising=False)
    monkeypatch.delenv("DHT_REQUIRE_BROWSER", raising=False)
    with pytest.raises(pytest.skip.Exception, match="chromium and chromedriver not found"):
        _need_browser()
    monkeypatch.setenv("CI", "1")
    with pytest.raises(pytest.fail.Exception, match="required here"):
        _need_browser()


@pytest.mark.parametrize("fmu", ["DhtPlant.fmu", "DhtCoordinatedController.fmu", "DhtBaselineController.fmu"])
def test_fmu_documentation_readable_at_1280_px(browser, tmp_path, fmu):
    """documentation/index.html of each FMU in a 1280 px window: the page itself does not scroll sideways
    (the variable table scrolls inside its box), the descriptions keep a readable width; the equations are
    MathML that Chromium lays out as mathematics (every <math> of non-zero size, laid out as math, the first
    fraction's numerator above its denominator, not beside it on one line of text)."""
    import zipfile

    from selenium.webdriver.common.by import By

    dist = require_fmus()
    with zipfile.ZipFile(dist / fmu) as z:
        z.extract("documentation/index.html", tmp_path)
    browser.set_window_size(1280, 900)
    try:
        browser.get((tmp_path / "documentation" / "index.html").as_uri())
        page_w, view_w = browser.execute_script(
            "return [document.documentElement.scrollWidth, document.documentElement.clientWidth]"
        )
        assert page_w <= view_w, f"the page is {page_w} px wide in a {view_w} px window"
        desc = browser.find_elements(By.CSS_SELECTOR, "td.desc")
        assert desc, "no description cells"
        widths = sorted(d.size["width"] for d in desc)
        assert widths[0] >= 250, f"a description column of {widths[0]} px (a word per line)"
        maths = browser.find_elements(By.TAG_NAME, "math")
        least = {"DhtPlant.fmu": 15, "DhtCoordinatedController.fmu": 3, "DhtBaselineController.fmu": 2}[fmu]
        assert len(maths) >= least, f"{len(maths)} MathML equations, expected at least {least}"
        empty = [m.get_attribute("alttext") for m in maths if m.size["width"] <= 0 or m.size["height"] <= 0]
        assert not empty, f"equations rendered with no size: {empty}"
        display = browser.execute_script("return getComputedStyle(document.querySelector('math')).display")
        assert "math" in display, f"<math> is laid out as {display!r}, not as MathML"
        if fmu != "DhtBaselineController.fmu":  # its formulas have no fraction
            num_bottom, den_top = browser.execute_script(
                "const f = document.querySelector('mfrac');"
                "return [f.children[0].getBoundingClientRect().bottom, f.children[1].getBoundingClientRect().top]"
            )
            assert num_bottom <= den_top + 0.5, f"numerator down to {num_bottom} px, denominator from {den_top} px"
        assert not [e for e in browser.get_log("browser") if e["level"] == "SEVERE"]
    finally:
        browser.set_window_size(1400, 1000)
