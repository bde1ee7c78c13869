"""What the browser tests share: Debian's headless chromium driven through chromedriver by
selenium, the ladder CLI of the build tree, and scratch folders.

A test whose browser, driver or selenium is missing exits with SKIP (77, the tests'
SKIP_RETURN_CODE in tests/browser/CMakeLists.txt) after saying what is missing; it never passes
without having looked.
"""

import os
import shutil
import subprocess
import sys
import tempfile
import time

SKIP = 77
CHROMIUM = os.environ.get("LADDER_CHROMIUM", "/usr/bin/chromium")
CHROMEDRIVER = os.environ.get("LADDER_CHROMEDRIVER", "/usr/bin/chromedriver")


def skip(reason):
    print(f"SKIPPED: {reason}", flush=True)
    sys.exit(SKIP)


def require_browser():
    """Skips (exit 77) unless chromium, chromedriver and selenium are all here."""
    missing = [p for p in (CHROMIUM, CHROMEDRIVER) if not os.access(p, os.X_OK)]
    if missing:
        skip(f"{' and '.join(missing)} missing (scripts/deps installs chromium and chromium-driver)")
    try:
        import selenium  # noqa: F401
    except ImportError:
        skip(f"the Python module selenium is missing for {sys.executable} "
             "(scripts/deps installs python3-selenium)")


def ladder_cli():
    cli = os.environ.get("LADDER_CLI", "")
    if not os.access(cli, os.X_OK):
        raise SystemExit(f"LADDER_CLI '{cli}' is not an executable: build ladder (cmake --build)")
    return cli


def ladder(*args, check=True):
    """Runs the ladder CLI; returns the completed process."""
    r = subprocess.run([ladder_cli(), *args], capture_output=True, text=True, timeout=300)
    if check and r.returncode != 0:
        raise AssertionError(f"ladder {' '.join(args)} exited {r.returncode}: {r.stderr}")
    return r


_scratch_dirs = []


def scratch(name):
    """A fresh folder for one test file's files under the test temp folder (TEST_TMPDIR, TMPDIR
    or /tmp); main() removes it when every test passed, unless LADDER_KEEP_TEST_FILES=1."""
    root = os.environ.get("TEST_TMPDIR") or tempfile.gettempdir()
    path = tempfile.mkdtemp(prefix=name + "-", dir=root)
    _scratch_dirs.append(path)
    return path


def write(path, text):
    with open(path, "w", encoding="utf-8") as f:
        f.write(text)
    return path


def start_browser():
    """Headless chromium with the page's console kept (goog:loggingPrefs)."""
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service
    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    for arg in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                "--window-size=1400,1100", "--autoplay-policy=no-user-gesture-required",
                "--mute-audio"):
        options.add_argument(arg)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(service=Service(CHROMEDRIVER), options=options)
    driver.set_script_timeout(60)
    return driver


def severe_console_entries(driver):
    """The page's console errors (SEVERE) since the last call."""
    return [e for e in driver.get_log("browser") if e.get("level") == "SEVERE"]


def wait_for(predicate, timeout=20.0, step=0.05, what="a condition"):
    """Polls `predicate` until it returns something true; returns that, or raises."""
    deadline = time.monotonic() + timeout
    while True:
        value = predicate()
        if value:
            return value
        if time.monotonic() > deadline:
            raise AssertionError(f"timed out after {timeout} s waiting for {what}")
        time.sleep(step)


def main(test_case_module):
    """Runs the module's unittest cases after the browser check; exit 0, 1 or 77."""
    import unittest
    require_browser()
    suite = unittest.defaultTestLoader.loadTestsFromModule(test_case_module)
    result = unittest.TextTestRunner(verbosity=2).run(suite)
    if result.wasSuccessful() and os.environ.get("LADDER_KEEP_TEST_FILES") != "1":
        for path in _scratch_dirs:
            shutil.rmtree(path, ignore_errors=True)
    elif _scratch_dirs:
        print(f"the test files are kept in {' '.join(_scratch_dirs)}", flush=True)
    sys.exit(0 if result.wasSuccessful() else 1)
