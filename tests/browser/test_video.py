"""`ladder render`'s videos in headless chromium (ctest browser.video).

A recorded run is rendered with the real CLI to WebM (VP8) and MP4 (H.264); a page with a <video>
element loads each from file://. The WebM must play: it reaches HAVE_FUTURE_DATA, its duration is
--seconds (within a frame), its size is the animation's 960 x 720, and its time advances when
played. The MP4 is checked the same way where this chromium decodes H.264, else with ffprobe where
installed; where OpenCV here cannot encode H.264, ladder must say so and name the formats to use.
"""

import json
import os
import shutil
import subprocess
import sys
import time
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import browser_harness as bh  # noqa: E402

CONFIG = """name = "video"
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
alpha_deg = 45
[run]
record = "all"
"""

PAGE = """<!DOCTYPE html>
<html><head><meta charset="utf-8"><title>video</title></head><body>
<video id="v" src="{src}" muted preload="auto" playsinline></video>
</body></html>
"""

# The <video> element's state: resolves once it can play on (readyState >= 3) or has failed.
LOADED = """
var done = arguments[arguments.length - 1], v = document.getElementById('v');
function report() {
  done({ready: v.readyState, duration: v.duration, width: v.videoWidth, height: v.videoHeight,
        error: v.error ? v.error.code + ' ' + v.error.message : null});
}
if (v.readyState >= 3 || v.error) { report(); return; }
v.addEventListener('canplay', report);
v.addEventListener('error', report);
setTimeout(report, 30000);
"""

PLAYED = """
var done = arguments[arguments.length - 1], v = document.getElementById('v');
v.play().then(function () {
  setTimeout(function () { done({time: v.currentTime, error: null}); }, 700);
}, function (e) { done({time: v.currentTime, error: String(e)}); });
"""


class Video(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = bh.scratch("ladder-browser-video")
        cls.db = os.path.join(cls.dir, "video.db")
        bh.ladder("run", bh.write(os.path.join(cls.dir, "video.toml"), CONFIG), "--db", cls.db,
                  "-q")
        cls.run_id = "1"
        cls.driver = bh.start_browser()

    @classmethod
    def tearDownClass(cls):
        cls.driver.quit()

    def render(self, name, seconds, fps, check=True):
        out = os.path.join(self.dir, name)
        started = time.monotonic()
        r = bh.ladder("render", self.db, "--run", self.run_id, "-o", out, "--optimal",
                      "--seconds", str(seconds), "--fps", str(fps), check=check)
        print(f"ladder render {name} --seconds {seconds} --fps {fps}: exit {r.returncode}, "
              f"{time.monotonic() - started:.2f} s"
              + (f", {os.path.getsize(out)} bytes" if os.path.exists(out) else ""), flush=True)
        if r.returncode == 0:
            self.assertEqual(r.stderr, "", "nothing but errors on stderr")
        return out, r

    def load(self, video):
        page = bh.write(os.path.join(self.dir, os.path.basename(video) + ".html"),
                        PAGE.format(src=os.path.basename(video)))
        self.driver.get("file://" + page)
        return self.driver.execute_async_script(LOADED)

    def assertPlays(self, video, seconds, fps):
        state = self.load(video)
        self.assertIsNone(state["error"], state)
        self.assertGreaterEqual(state["ready"], 3, state)
        self.assertAlmostEqual(state["duration"], seconds, delta=1.5 / fps, msg=state)
        self.assertEqual((state["width"], state["height"]), (960, 720))
        played = self.driver.execute_async_script(PLAYED)
        self.assertIsNone(played["error"], played)
        self.assertGreater(played["time"], 0.2, played)
        self.assertEqual(bh.severe_console_entries(self.driver), [])
        return state

    def test_webm_plays_for_the_seconds_asked(self):
        for seconds, fps in ((2, 10), (1.5, 24)):
            out, _ = self.render(f"run-{seconds}s-{fps}.webm", seconds, fps)
            with open(out, "rb") as f:
                self.assertEqual(f.read(4), b"\x1a\x45\xdf\xa3", "an EBML (Matroska/WebM) file")
            state = self.assertPlays(out, seconds, fps)
            print(f"  chromium: duration {state['duration']:.3f} s, "
                  f"{state['width']} x {state['height']}", flush=True)

    def test_more_frames_than_the_motion_has_samples_keep_the_length(self):
        # The motion at L = 200, alpha = 45 has 207 samples; 25 s at 10 fps is more frames than
        # that, each sample shown on one frame or more.
        out, _ = self.render("long.webm", 25, 10)
        self.assertPlays(out, 25, 10)

    def test_mp4_is_h264_or_refused_naming_what_to_use(self):
        out, r = self.render("run.mp4", 2, 10, check=False)
        if r.returncode != 0:
            self.assertEqual(r.returncode, 2, r.stderr)
            self.assertIn("no H.264 (libx264) encoder", r.stderr)
            self.assertIn("write .webm or .avi instead", r.stderr)
            print("  OpenCV here cannot encode H.264; refused as expected", flush=True)
            return
        with open(out, "rb") as f:
            mp4 = f.read()
        self.assertIn(b"ftyp", mp4[:16])
        self.assertIn(b"avc1", mp4, "an H.264 ('avc1') track")
        can = self.driver.execute_script(
            "return document.createElement('video').canPlayType('video/mp4; "
            "codecs=\"avc1.64001f\"')")
        state = self.load(out)
        if state["error"] is None and state["ready"] >= 3:
            self.assertPlays(out, 2, 10)
            print(f"  chromium plays the MP4 (canPlayType: '{can}'): duration "
                  f"{state['duration']:.3f} s", flush=True)
            return
        print(f"  chromium does not play H.264 here (canPlayType '{can}', {state})", flush=True)
        ffprobe = shutil.which("ffprobe")
        if ffprobe is None:
            print("  ffprobe is not installed: the MP4's duration is not checked", flush=True)
            return
        probe = json.loads(subprocess.run(
            [ffprobe, "-v", "error", "-show_streams", "-of", "json", out],
            capture_output=True, text=True, check=True).stdout)["streams"][0]
        self.assertEqual(probe["codec_name"], "h264")
        self.assertEqual((probe["width"], probe["height"]), (960, 720))
        self.assertAlmostEqual(float(probe["duration"]), 2, delta=0.15)


if __name__ == "__main__":
    bh.main(sys.modules[__name__])
