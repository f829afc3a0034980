"""Opening a report.html in headless Chromium (selenium + Debian's chromium and chromium-driver).

:func:`open_report` loads a page, waits for its figures, and returns what the browser test checks: the
console messages of level SEVERE, the tables, the size of every rendered plot, and a screenshot (PNG bytes).
Used by tests/test_report_browser.py and, to write docs/img/report-*.png, by scripts/readme-figures.sh.
"""

import io
import os
import shutil
import time
from pathlib import Path

CHROMIUM = ("chromium", "chromium-browser", "google-chrome")
DRIVER = ("chromedriver", "chromium-driver")


def find_browser():
    """(chromium, chromedriver) paths, or None when either is absent."""
    browser = next((shutil.which(b) for b in CHROMIUM if shutil.which(b)), None)
    driver = next((shutil.which(d) for d in DRIVER if shutil.which(d)), None)
    if browser is None or driver is None:
        return None
    return browser, driver


def driver(width: int = 1400, height: int = 1000):
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    found = find_browser()
    if found is None:
        raise RuntimeError("chromium and chromedriver not found (Debian: apt-get install chromium chromium-driver)")
    browser, drv = found
    opts = webdriver.ChromeOptions()
    opts.binary_location = browser
    for a in (
        "--headless=new",
        "--no-sandbox",
        "--disable-dev-shm-usage",
        "--disable-gpu",
        f"--window-size={width},{height}",
        "--hide-scrollbars",
    ):
        opts.add_argument(a)
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    return webdriver.Chrome(service=Service(drv), options=opts)


def open_report(drv, path: str, timeout_s: float = 30.0) -> dict:
    """Load the page, wait until every eagerly drawn figure is drawn; what the page shows."""
    from selenium.webdriver.common.by import By

    drv.get(Path(os.path.abspath(path)).as_uri())
    t0 = time.perf_counter()
    script = (
        "var s=document.querySelectorAll('script.figspec[data-lazy=\"0\"]');"
        "var n=0;s.forEach(function(x){var el=document.getElementById(x.dataset.target);"
        "if(el && el.querySelector('.main-svg'))n++;});return [s.length,n];"
    )
    while True:
        total, drawn = drv.execute_script(script)
        if drawn >= total or time.perf_counter() - t0 > timeout_s:
            break
        time.sleep(0.2)
    plots = [
        (el.size["width"], el.size["height"])
        for el in drv.find_elements(By.CSS_SELECTOR, "div.plot")
        if el.find_elements(By.CSS_SELECTOR, ".main-svg")
    ]
    tables = len(drv.find_elements(By.TAG_NAME, "table"))
    logs = drv.get_log("browser")
    return {
        "figures": total,
        "drawn": drawn,
        "plots": plots,
        "tables": tables,
        "errors": [e for e in logs if e.get("level") == "SEVERE"],
        "kind": drv.find_element(By.TAG_NAME, "body").get_attribute("data-report-kind"),
        "seconds": time.perf_counter() - t0,
    }


def screenshot(drv, path: str = None) -> bytes:
    """A PNG of the window; written to ``path`` when given."""
    png = drv.get_screenshot_as_png()
    if path:
        Path(path).parent.mkdir(parents=True, exist_ok=True)
        Path(path).write_bytes(png)
    return png


def pixel_std(png: bytes) -> float:
    """The standard deviation of the screenshot's pixel values (0 for a blank page)."""
    import matplotlib.image as mpimg
    import numpy as np

    img = mpimg.imread(io.BytesIO(png), format="png")
    return float(np.asarray(img, dtype=float)[..., :3].std())
