#!/usr/bin/env python3
"""Takes a picture of one motion figure's viewer in a report page, its viewer unfolded and moved
to a sample, with Debian's headless chromium through selenium (scripts/docs-images uses it).

Usage: scripts/viewer-screenshot.py REPORT/index.html FIGURE_ID FRACTION OUT.png
FRACTION in [0, 1] is how far into the motion the viewer stands."""

import sys

from selenium import webdriver
from selenium.webdriver.chrome.options import Options
from selenium.webdriver.chrome.service import Service


def main():
    if len(sys.argv) != 5:
        sys.exit(__doc__)
    page, figure, fraction, out = sys.argv[1], sys.argv[2], float(sys.argv[3]), sys.argv[4]
    options = Options()
    for argument in ("--headless", "--no-sandbox", "--disable-gpu", "--window-size=1400,1800",
                     "--hide-scrollbars"):
        options.add_argument(argument)
    options.binary_location = "/usr/bin/chromium"
    driver = webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=options)
    try:
        driver.get("file://" + page)
        element = driver.find_element("id", figure)
        driver.execute_script(
            "const figure = arguments[0];"
            "for (const d of figure.querySelectorAll('details')) d.open = true;"
            "const v = window.ladderViewers[arguments[1]];"
            "v.seek(Math.round(arguments[2] * (v.samples - 1)));"
            "figure.scrollIntoView();",
            element, figure + "-viewer", fraction)
        element.screenshot(out)
    finally:
        driver.quit()


if __name__ == "__main__":
    main()
