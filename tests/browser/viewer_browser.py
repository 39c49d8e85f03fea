"""Shared pieces of the browser tests: a headless Debian Chromium driven by Selenium.

The browser starts with a fresh profile and every network feature off (the pages are
self-contained and load from file://), so the tests run the same on a closed machine.
"""
import argparse
import contextlib
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

from selenium import webdriver
from selenium.common.exceptions import TimeoutException
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.by import By
from selenium.webdriver.support.ui import WebDriverWait

CHROMIUM = os.environ.get("SILO_CHROMIUM", "/usr/bin/chromium")
CHROMEDRIVER = os.environ.get("SILO_CHROMEDRIVER", "/usr/bin/chromedriver")
WAIT_SECONDS = 60  # generous: the machine may be busy building


def parse_arguments(doc):
    """--silo SILO --work DIR of a browser test (DIR made absolute), and the argv left for unittest."""
    p = argparse.ArgumentParser(description=doc.splitlines()[0])
    p.add_argument("--silo", required=True)
    p.add_argument("--work", required=True, help="folder for the pages, screenshots and timings")
    args, rest = p.parse_known_args()
    args.work = os.path.abspath(args.work)
    return args, [sys.argv[0]] + rest


def start_browser(width=1400, height=1000):
    """A headless Chromium with a fresh --user-data-dir; returns (driver, profile dir)."""
    profile = tempfile.mkdtemp(prefix="silo-chromium-")
    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    for arg in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
                "--disable-component-update", "--disable-sync", "--no-first-run", "--disable-extensions",
                "--disable-default-apps", "--user-data-dir=" + profile, "--window-size=%d,%d" % (width, height),
                "--force-device-scale-factor=1", "--hide-scrollbars"):
        options.add_argument(arg)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    service = Service(CHROMEDRIVER, log_path=os.devnull)
    driver = webdriver.Chrome(service=service, options=options)
    driver.set_page_load_timeout(WAIT_SECONDS)
    driver.set_script_timeout(WAIT_SECONDS)
    return driver, profile


def stop_browser(driver, profile):
    with contextlib.suppress(Exception):
        driver.quit()
    shutil.rmtree(profile, ignore_errors=True)


def console_errors(driver):
    """Console messages of level SEVERE since the last call (errors, uncaught exceptions)."""
    return [e for e in driver.get_log("browser") if e.get("level") == "SEVERE"]


def open_page(driver, path):
    """Loads a page from file:// and waits until every viewer on it is ready.

    Returns the seconds from the start of the load until the last viewer was ready."""
    driver.get_log("browser")  # drop messages of earlier pages
    t0 = time.perf_counter()
    driver.get("file://" + os.path.abspath(path))
    try:
        WebDriverWait(driver, WAIT_SECONDS, poll_frequency=0.05).until(
            lambda d: d.execute_script(
                "const v = document.querySelectorAll('[data-silo-viewer]');"
                "return v.length > 0 && [...v].every(e => e.getAttribute('data-silo-viewer') !== 'loading');"))
    except TimeoutException:
        raise AssertionError("%s: the viewer never left 'loading' (console: %s)" % (path, console_errors(driver)))
    states = driver.execute_script(
        "return [...document.querySelectorAll('[data-silo-viewer]')].map(e => e.getAttribute('data-silo-viewer'))")
    if any(s != "ready" for s in states):
        raise AssertionError("%s: viewer states %s, console: %s" % (path, states, console_errors(driver)))
    return time.perf_counter() - t0


# What the canvas holds, read in the page (getImageData): a hash of every pixel and the number
# of pixels of the colours the tests look for, counted with the same thresholds as below.
PIXELS_JS = """
const c = document.querySelector('.silo-viewer canvas');
const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
let h = 2166136261 >>> 0, blue = 0, red = 0, green = 0;
for (let k = 0; k < d.length; k += 4) {
  const r = d[k], g = d[k + 1], b = d[k + 2];
  h = Math.imul(h ^ (r | (g << 8) | (b << 16)), 16777619) >>> 0;
  if (b - r > 70 && b - g > 40) ++blue;          // the contacts' blue, also antialiased over a disk
  if (r - g > 100 && r - b > 100) ++red;         // the arches' red
  if (g - r > 50 && g - b > 30) ++green;         // the support arrows' green
}
return {hash: h, blue: blue, red: red, green: green, width: c.width, height: c.height};
"""


def settle(driver):
    """Waits for the next two animation frames (a pending redraw has been painted)."""
    driver.execute_async_script("const done = arguments[0];"
                                "requestAnimationFrame(() => requestAnimationFrame(() => done()));")


def canvas_pixels(driver):
    """Hash and colour counts of the (first) viewer's canvas, after any pending redraw."""
    settle(driver)
    return driver.execute_script(PIXELS_JS)


def click_at(driver, x, y):
    """Clicks the (first) viewer's canvas at the point (x, y) of the packing, in disk diameters.

    The pointer goes there first: pointing at a disk fills the details panel, which may move the
    canvas; the click then goes to the point where it is now."""
    from selenium.webdriver.common.action_chains import ActionChains
    canvas = driver.find_element(By.CSS_SELECTOR, ".silo-viewer canvas")
    # The point in the middle of the window (a long page may have it below the fold).
    driver.execute_script("const p = document.querySelector('.silo-viewer').siloViewer"
                          ".toClient(arguments[0], arguments[1]); window.scrollBy(0, p.y - innerHeight / 2)", x, y)
    settle(driver)
    for click in (False, True):
        at = driver.execute_script("return document.querySelector('.silo-viewer').siloViewer"
                                   ".toClient(arguments[0], arguments[1])", x, y)
        rect = driver.execute_script("return arguments[0].getBoundingClientRect()", canvas)
        chain = ActionChains(driver).move_to_element_with_offset(
            canvas, at["x"] - (rect["left"] + rect["width"] / 2), at["y"] - (rect["top"] + rect["height"] / 2))
        (chain.click() if click else chain).perform()
        settle(driver)


def viewers(driver):
    return driver.find_elements(By.CSS_SELECTOR, "[data-silo-viewer]")


def run(cmd, **kw):
    """Runs a command, failing with its stderr."""
    p = subprocess.run(cmd, capture_output=True, text=True, **kw)
    if p.returncode != 0:
        raise AssertionError("%s failed (%d): %s" % (" ".join(map(str, cmd)), p.returncode, p.stderr.strip()))
    return p


def write_json(path, obj):
    with open(path, "w") as f:
        json.dump(obj, f, indent=2)
        f.write("\n")


def _descendants(pid):
    """Process ids of the processes below `pid` (from /proc)."""
    children = {}
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            with open("/proc/%s/stat" % entry) as f:
                fields = f.read().rsplit(")", 1)[1].split()
            children.setdefault(int(fields[1]), []).append(int(entry))
        except OSError:
            continue
    out, todo = [], [pid]
    while todo:
        p = todo.pop()
        for c in children.get(p, []):
            out.append(c)
            todo.append(c)
    return out


def browser_cpu_seconds(driver):
    """CPU time (user + system) used so far by every process of the browser: unlike wall time,
    it does not grow when other work on the machine slows the browser down."""
    tick = os.sysconf("SC_CLK_TCK")
    total = 0
    for pid in _descendants(driver.service.process.pid):
        try:
            with open("/proc/%d/stat" % pid) as f:
                fields = f.read().rsplit(")", 1)[1].split()
            total += int(fields[11]) + int(fields[12])
        except OSError:
            continue
    return total / tick
