"""The report page's trajectory viewer in headless chromium (ctest browser.viewer).

Tiny sweeps are run with the real CLI and reported with specs of the test's own (a recorded run
with its optimal motion as the ghost, the optimal motion alone, a run of four robots meeting a
wall) and with the paper spec (its 8 motion figures). The pages are opened from file:// and driven
through their controls: Play advances the frames, Pause stops them, the slider (set by script, and
by the keyboard) moves the robots to the motion's stored positions at that sample, the speed
changes the rate, the readouts follow, the ghost is where the optimal motion is at that time,
obstacles and the collision are drawn, and the console stays free of errors.
"""

import math
import os
import sqlite3
import sys
import time
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import browser_harness as bh  # noqa: E402

PAPER_CONFIG = """name = "viewer-paper"
[world]
plugin = "ideal_spring"
[controller]
plugin = "alg2"
s = 3
c = 0.5
[solver]
plugin = "chen_optimal"
[instance]
L = 200
alpha_deg = 1
[run]
record = "all"
"""

PAPER_SPEC = """title = "viewer test"
claims = false
[[figure]]
id = "run"
type = "trajectory"
title = "ALG2 c = 0.5 with the optimal motion"
overlay_optimal = true
query = "SELECT id AS run_id FROM runs WHERE experiment_id = :experiment ORDER BY id LIMIT 1"
[[figure]]
id = "optimal"
type = "trajectory"
title = "the optimal motion"
source = "optimal"
query = "SELECT id AS run_id FROM runs WHERE experiment_id = :experiment ORDER BY id LIMIT 1"
[[figure]]
id = "steps"
type = "lines"
query = "SELECT alpha_deg AS x, steps AS y FROM runs WHERE experiment_id = :experiment"
"""

# Four robots carry a square into a wall, which robot 1 meets (as in tests/e2e/report_cli_test.cc).
SCENE_CONFIG = """name = "viewer-square"
[world]
plugin = "ideal_spring"
[controller]
plugin = "goal_seeker"
[scene]
payload = [[-40, -40], [40, -40], [40, 40], [-40, 40]]
start = [0, 0, 0]
goal = [500, 0, 45]
robot_radius = 8
bounds = [[-100, -300], [700, 300]]
obstacles = [[[250, -30], [280, -30], [280, 200], [250, 200]]]
[run]
record = "all"
max_steps = 3000
"""

# The instances of the paper's motion figures on a small grid (as tests/e2e/report_cli_test.cc's
# small paper sweep): the paper spec draws every figure from it.
SMALL_PAPER_CONFIG = """name = "viewer-small-paper"
[world]
plugin = "ideal_spring"
[controller]
plugin = "alg1"
[solver]
plugin = "chen_optimal"
[instance]
L = 200
alpha_deg = 1
[run]
record = "instance.alpha_deg in [1, 45]"
[sweep]
controller = [{ plugin = "alg1", s = 3 }, { plugin = "alg2", s = 3, c = 0.5 }]
"instance.L" = [200, 400]
"instance.alpha_deg" = [1, 20, 45, 70]
"""

SCENE_SPEC = """title = "scene viewer test"
claims = false
[[figure]]
id = "square"
type = "trajectory"
title = "a square into a wall"
query = "SELECT id AS run_id FROM runs WHERE experiment_id = :experiment ORDER BY id LIMIT 1"
"""

STATE = """
var v = window.ladderViewers[arguments[0]], el = document.getElementById(arguments[0]);
return {index: v.index, time: v.time, playhead: v.playhead, playing: v.playing, speed: v.speed,
        rate: v.rate, samples: v.samples, now: window.performance.now(), robots: v.robots(),
        ghost: v.ghost(), frame: el.getAttribute('data-frame'),
        attr_playing: el.getAttribute('data-playing'),
        time_text: el.querySelector('.lv-time').textContent,
        sigma_text: Array.from(el.querySelectorAll('.lv-sigma')).map(function (s) {
          return s.textContent; })};
"""

PIXEL = """
var c = document.querySelector('#' + arguments[0] + ' canvas').getContext('2d');
return Array.from(c.getImageData(Math.round(arguments[1]), Math.round(arguments[2]), 1, 1).data);
"""

# Pixels of the canvas within `tolerance` (sum of channel differences) of an RGB colour.
COUNT_RGB = """
var canvas = document.querySelector('#' + arguments[0] + ' canvas');
var d = canvas.getContext('2d').getImageData(0, 0, canvas.width, canvas.height).data, n = 0;
for (var i = 0; i < d.length; i += 4) {
  if (Math.abs(d[i] - arguments[1]) + Math.abs(d[i + 1] - arguments[2]) +
      Math.abs(d[i + 2] - arguments[3]) <= arguments[4]) ++n;
}
return n;
"""

SCRUB = """
var s = document.querySelector('#' + arguments[0] + ' .lv-slider');
s.value = String(arguments[1]);
s.dispatchEvent(new Event('input', {bubbles: true}));
"""


def hex_rgb(colour):
    return [int(colour[i:i + 2], 16) for i in (1, 3, 5)]


class Viewer(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = bh.scratch("ladder-browser-viewer")
        cls.db = os.path.join(cls.dir, "paper.db")
        bh.ladder("run", bh.write(os.path.join(cls.dir, "paper.toml"), PAPER_CONFIG), "--db",
                  cls.db, "-q")
        out = os.path.join(cls.dir, "report")
        started = time.monotonic()
        bh.ladder("report", cls.db, "-o", out, "--spec",
                  bh.write(os.path.join(cls.dir, "spec.toml"), PAPER_SPEC))
        print(f"report: {time.monotonic() - started:.2f} s, index.html "
              f"{os.path.getsize(os.path.join(out, 'index.html'))} bytes", flush=True)
        cls.index = "file://" + os.path.join(out, "index.html")
        scene_db = os.path.join(cls.dir, "square.db")
        bh.ladder("run", bh.write(os.path.join(cls.dir, "square.toml"), SCENE_CONFIG), "--db",
                  scene_db, "-q")
        scene_out = os.path.join(cls.dir, "scene-report")
        bh.ladder("report", scene_db, "-o", scene_out, "--spec",
                  bh.write(os.path.join(cls.dir, "scene-spec.toml"), SCENE_SPEC))
        cls.scene_index = "file://" + os.path.join(scene_out, "index.html")
        with sqlite3.connect(f"file:{cls.db}?mode=ro", uri=True) as db:
            run_id = db.execute("SELECT id FROM runs ORDER BY id LIMIT 1").fetchone()[0]
            cls.rows = db.execute(
                "SELECT t, ax, ay, bx, by, sigma_a, sigma_b FROM trajectories WHERE run_id = ? "
                "ORDER BY t", (run_id,)).fetchall()
            cls.optimal = db.execute(
                "SELECT t, ax, ay, bx, by FROM optimal_trajectories WHERE run_id = ? ORDER BY t",
                (run_id,)).fetchall()
        paper_db = os.path.join(cls.dir, "small-paper.db")
        bh.ladder("run", bh.write(os.path.join(cls.dir, "small-paper.toml"), SMALL_PAPER_CONFIG),
                  "--db", paper_db, "-q")
        paper_out = os.path.join(cls.dir, "paper-report")
        bh.ladder("report", paper_db, "-o", paper_out)
        cls.paper_index = "file://" + os.path.join(paper_out, "index.html")
        cls.driver = bh.start_browser()

    @classmethod
    def tearDownClass(cls):
        cls.driver.quit()

    def open(self, url):
        self.driver.get(url)
        bh.wait_for(lambda: self.driver.execute_script(
            "return !!(window.ladderViewers && Object.keys(window.ladderViewers).length)"),
            what="the viewers to start")

    def state(self, vid):
        return self.driver.execute_script(STATE, vid)

    def unfold(self, vid):
        """Opens the figure's "Play the motion" by clicking it, as a reader would."""
        from selenium.webdriver.common.by import By
        details = self.driver.find_element(By.CSS_SELECTOR, f"#{vid.removesuffix('-viewer')} "
                                           "details.lv-details")
        if details.get_attribute("open") is None:
            details.find_element(By.TAG_NAME, "summary").click()
        return details

    def button(self, vid):
        from selenium.webdriver.common.by import By
        return self.driver.find_element(By.CSS_SELECTOR, f"#{vid} .lv-play")

    def set_speed(self, vid, value):
        from selenium.webdriver.common.by import By
        from selenium.webdriver.support.ui import Select
        Select(self.driver.find_element(By.CSS_SELECTOR, f"#{vid} .lv-speed")).select_by_value(
            value)

    def assertNoConsoleErrors(self):
        self.assertEqual(bh.severe_console_entries(self.driver), [])
        self.assertEqual(self.driver.execute_script(
            "return Array.from(document.querySelectorAll('[data-error]')).map("
            "function (e) { return e.id + ': ' + e.getAttribute('data-error'); })"), [])

    def test_1_page_is_self_contained_and_starts_paused(self):
        self.open(self.index)
        self.assertEqual(sorted(self.driver.execute_script(
            "return Object.keys(window.ladderViewers)")), ["optimal-viewer", "run-viewer"])
        # Nothing fetched but the page's own files.
        resources = self.driver.execute_script(
            "return performance.getEntriesByType('resource').map(function (e) { return e.name; })")
        self.assertTrue(all(r.startswith("file://") for r in resources), resources)
        self.assertEqual(self.driver.execute_script(
            "return document.querySelectorAll('script[src]').length"), 0)
        s = self.state("run-viewer")
        self.assertEqual((s["index"], s["frame"], s["playing"], s["attr_playing"]),
                         (0, "0", False, "false"))
        self.assertEqual(s["samples"], len(self.rows))  # a short motion is embedded whole
        self.assertNoConsoleErrors()

    def test_2_play_advances_and_pause_stops(self):
        self.open(self.index)
        vid = "run-viewer"
        self.unfold(vid)
        self.button(vid).click()
        time.sleep(1.0)
        s = self.state(vid)
        self.assertTrue(s["playing"])
        self.assertEqual(s["attr_playing"], "true")
        self.assertEqual(self.button(vid).text, "Pause")
        self.assertGreater(s["index"], 0)
        self.assertEqual(s["frame"], str(s["index"]))
        self.assertLess(s["index"], s["samples"] - 1, "1x plays the motion in 10 s, not 1 s")
        self.button(vid).click()
        paused = self.state(vid)
        self.assertFalse(paused["playing"])
        time.sleep(0.6)
        later = self.state(vid)
        self.assertEqual(later["index"], paused["index"])
        self.assertEqual(later["attr_playing"], "false")
        self.assertEqual(self.button(vid).text, "Play")
        self.assertNoConsoleErrors()

    def test_3_the_slider_moves_the_robots_to_the_stored_positions(self):
        self.open(self.index)
        vid = "run-viewer"
        self.unfold(vid)
        data = self.driver.execute_script(f"return window.ladderViewers['{vid}'].data")
        before = self.state(vid)
        count = len(self.rows)
        for k in (count // 3, (2 * count) // 3, count - 1, 1):
            self.driver.execute_script(SCRUB, vid, k)
            s = self.state(vid)
            self.assertEqual((s["index"], s["frame"]), (k, str(k)))
            t, ax, ay, bx, by, sa, sb = self.rows[k]
            # The embedded data is the DB's, to 6 significant digits ...
            m = data["motion"]
            self.assertAlmostEqual(m["t"][k], t, delta=1e-5 * max(1, abs(t)))
            for got, want in ((m["p"][0][2 * k], ax), (m["p"][0][2 * k + 1], ay),
                              (m["p"][1][2 * k], bx), (m["p"][1][2 * k + 1], by)):
                self.assertAlmostEqual(got, want, delta=1e-5 * max(1, abs(want)))
            # ... and the robots are drawn there.
            for robot, (x, y) in enumerate(((ax, ay), (bx, by))):
                px = self.driver.execute_script(
                    f"return window.ladderViewers['{vid}'].toCanvas(arguments[0], arguments[1])",
                    x, y)
                self.assertAlmostEqual(s["robots"][robot][0], px[0], delta=0.01)
                self.assertAlmostEqual(s["robots"][robot][1], px[1], delta=0.01)
                # A filled disk of the robot's colour at its centre (unless the other robot or
                # the ladder covers it).
                pixel = self.driver.execute_script(PIXEL, vid, px[0], px[1])[:3]
                colour = hex_rgb(data["colors"][robot])
                self.assertLessEqual(sum(abs(a - b) for a, b in zip(pixel, colour)), 60,
                                     f"robot {robot} at sample {k}: {pixel} vs {colour}")
            self.assertNotEqual(s["robots"], before["robots"])
            self.assertNotEqual(s["time_text"], before["time_text"])
            self.assertTrue(s["time_text"].startswith(f"t = {t:.1f}") or
                            abs(float(s["time_text"].split()[2]) - t) <= 0.051, s["time_text"])
            self.assertEqual(len(s["sigma_text"]), 2)
            self.assertTrue(s["sigma_text"][0].startswith("sigma_A = "), s["sigma_text"])
            self.assertAlmostEqual(float(s["sigma_text"][0].split()[2]), sa, delta=0.0051)
            self.assertAlmostEqual(float(s["sigma_text"][1].split()[2]), sb, delta=0.0051)
            before = s
        # The keyboard moves the slider too: Home to the first sample, End to the last.
        from selenium.webdriver.common.by import By
        from selenium.webdriver.common.keys import Keys
        slider = self.driver.find_element(By.CSS_SELECTOR, f"#{vid} .lv-slider")
        slider.send_keys(Keys.HOME)
        self.assertEqual(self.state(vid)["index"], 0)
        slider.send_keys(Keys.END)
        self.assertEqual(self.state(vid)["index"], count - 1)
        self.assertNoConsoleErrors()

    def rate(self, vid, speed, seconds):
        """The playhead's motion time per second of the page's clock while playing at `speed`,
        measured over about `seconds` (well within the motion: 1x plays it in 10 s)."""
        self.driver.execute_script(SCRUB, vid, 0)
        self.set_speed(vid, speed)
        self.button(vid).click()
        time.sleep(0.1)
        a = self.state(vid)
        time.sleep(seconds)
        b = self.state(vid)
        self.button(vid).click()
        self.assertTrue(a["playing"] and b["playing"], f"still playing after {seconds} s")
        self.assertEqual(b["speed"], float(speed))
        self.assertGreater(b["index"], a["index"])
        return (b["playhead"] - a["playhead"]) / ((b["now"] - a["now"]) / 1000)

    def test_4_speed_changes_the_rate(self):
        self.open(self.index)
        vid = "run-viewer"
        self.unfold(vid)
        one = self.rate(vid, "1", 1.0)
        four = self.rate(vid, "4", 0.6)
        nominal = self.state(vid)["rate"]
        print(f"rate at 1x {one:.3f}, at 4x {four:.3f} (nominal {nominal:.3f}) motion time/s",
              flush=True)
        self.assertAlmostEqual(one / nominal, 1.0, delta=0.25)
        self.assertAlmostEqual(four / one, 4.0, delta=0.8)
        # At 8x the whole motion plays in 1.25 s and stops at its last sample.
        self.driver.execute_script(SCRUB, vid, 0)
        self.set_speed(vid, "8")
        self.button(vid).click()
        end = bh.wait_for(lambda: (lambda s: s if not s["playing"] else None)(self.state(vid)),
                          timeout=10, what="the motion to end")
        self.assertEqual(end["index"], end["samples"] - 1)
        self.assertEqual(self.button(vid).text, "Play")
        # Play at the end starts again from the first sample.
        self.set_speed(vid, "0.25")
        self.button(vid).click()
        s = self.state(vid)
        self.assertTrue(s["playing"])
        self.assertLess(s["index"], s["samples"] // 4)
        self.button(vid).click()
        self.assertNoConsoleErrors()

    def test_5_the_ghost_is_the_optimal_motion_at_the_same_time(self):
        self.open(self.index)
        vid = "run-viewer"
        self.unfold(vid)
        count = len(self.rows)
        ghost_seen = 0
        for k in (0, count // 4, count // 2):
            self.driver.execute_script(SCRUB, vid, k)
            s = self.state(vid)
            self.assertIsNotNone(s["ghost"])
            self.assertEqual(len(s["ghost"]), 2)
            t = self.rows[k][0]
            # The optimal motion at time t, between its samples.
            o = self.optimal
            j = max(i for i in range(len(o)) if o[i][0] <= t) if t >= o[0][0] else 0
            j1 = min(j + 1, len(o) - 1)
            f = 0.0 if j1 == j or t >= o[-1][0] else (t - o[j][0]) / (o[j1][0] - o[j][0])
            for robot in range(2):
                x = o[j][1 + 2 * robot] + f * (o[j1][1 + 2 * robot] - o[j][1 + 2 * robot])
                y = o[j][2 + 2 * robot] + f * (o[j1][2 + 2 * robot] - o[j][2 + 2 * robot])
                px = self.driver.execute_script(
                    f"return window.ladderViewers['{vid}'].toCanvas(arguments[0], arguments[1])",
                    x, y)
                self.assertAlmostEqual(s["ghost"][robot][0], px[0], delta=0.05)
                self.assertAlmostEqual(s["ghost"][robot][1], px[1], delta=0.05)
                # Drawn: not the white background at its centre.
                scale = self.driver.execute_script(f"return window.ladderViewers['{vid}'].scale")
                radius = 10 * scale
                if all(math.dist(px, r) > radius + 3 for r in s["robots"]):
                    pixel = self.driver.execute_script(PIXEL, vid, px[0], px[1])[:3]
                    self.assertNotEqual(pixel, [255, 255, 255], f"ghost {robot} at sample {k}")
                    ghost_seen += 1
        self.assertGreater(ghost_seen, 0, "the ghost never stood apart from the robots")
        # The optimal motion alone: no ghost, no sigma readout.
        s = self.state("optimal-viewer")
        self.assertIsNone(s["ghost"])
        self.assertEqual(s["sigma_text"], [])
        self.assertNoConsoleErrors()

    def test_6_a_scene_of_four_robots_with_a_wall_and_a_collision(self):
        self.open(self.scene_index)
        vid = "square-viewer"
        self.unfold(vid)
        s = self.state(vid)
        self.assertEqual(len(s["robots"]), 4)
        self.assertEqual(len(s["sigma_text"]), 4)
        data = self.driver.execute_script(f"return window.ladderViewers['{vid}'].data")
        self.assertEqual(len(data["obstacles"]), 1)
        self.assertIsNotNone(data["bounds"])
        # The wall's fill (222, 214, 198) at its middle; the collision's red (200, 0, 0) only at
        # the last sample.
        wall = self.driver.execute_script(
            f"return window.ladderViewers['{vid}'].toCanvas(265, 85)")
        self.assertLessEqual(sum(abs(a - b) for a, b in zip(
            self.driver.execute_script(PIXEL, vid, wall[0], wall[1])[:3], (222, 214, 198))), 6)
        self.assertEqual(self.driver.execute_script(COUNT_RGB, vid, 200, 0, 0, 30), 0)
        self.driver.execute_script(SCRUB, vid, s["samples"] - 1)
        self.assertGreater(self.driver.execute_script(COUNT_RGB, vid, 200, 0, 0, 30), 20)
        for robot in range(4):
            colour = hex_rgb(data["colors"][robot])
            self.assertGreater(self.driver.execute_script(COUNT_RGB, vid, *colour, 12), 20)
        self.assertNoConsoleErrors()

    def test_7_the_paper_reports_eight_viewers_all_play(self):
        self.open(self.paper_index)
        ids = ["fig02-L200", "fig02-L400", "fig05", "fig06", "fig08", "fig10", "fig12", "fig13"]
        self.assertEqual(sorted(self.driver.execute_script(
            "return Object.keys(window.ladderViewers)")), sorted(i + "-viewer" for i in ids))
        for figure in ids:
            vid = figure + "-viewer"
            self.unfold(vid)
            s = self.state(vid)
            # Figs. 8, 10, 12 and 13 overlay the optimal motion; Figs. 2, 5 and 6 are it.
            self.assertEqual(s["ghost"] is not None, figure in ("fig08", "fig10", "fig12", "fig13"),
                             figure)
            self.driver.execute_script(SCRUB, vid, s["samples"] // 2)
            moved = self.state(vid)
            self.assertEqual(moved["index"], s["samples"] // 2)
            self.assertNotEqual(moved["robots"], s["robots"], figure)
        # The PNGs are still all shown (the page's own load check).
        self.assertEqual(self.driver.execute_script(
            "return document.body.getAttribute('data-images-shown')"), "21/21")
        self.assertNoConsoleErrors()


if __name__ == "__main__":
    bh.main(sys.modules[__name__])
