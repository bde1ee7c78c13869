"""Ctrl-C during ladder.sweep(): the finished runs are stored, the experiment is marked
interrupted (and resumable), and KeyboardInterrupt is raised."""

import os
import signal
import threading
import time
import unittest

import ladder
from common import CONFIGS, TempDirTest

SWEEP_L200 = os.path.join(CONFIGS, "sweep-l200.toml")
# 10080 points (sweep-l200 at 28 lengths): seconds on one thread, far longer than the signal takes.
LONG = {"instance.L": "200:1550:50"}


class Interrupt(TempDirTest):
    def interrupted_sweep(self, db):
        """A sweep sent SIGINT from a timer thread once some of its runs are finished."""
        finished = threading.Event()
        progress = []

        def on_progress(done, planned):
            progress.append(done)
            if done >= 20:
                finished.set()

        def send():
            if finished.wait(60):
                os.kill(os.getpid(), signal.SIGINT)

        timer = threading.Thread(target=send)
        timer.start()
        try:
            with self.assertRaises(KeyboardInterrupt):
                ladder.sweep(SWEEP_L200, db=db, threads=1, sweep=LONG, progress=on_progress)
        finally:
            finished.set()
            timer.join()
        return progress

    def test_ctrl_c_stores_the_finished_runs_and_raises_keyboard_interrupt(self):
        db = self.path("interrupted.db")
        self.interrupted_sweep(db)
        e = ladder.experiments(db)
        self.assertEqual(len(e), 1)
        self.assertEqual(e.loc[0, "status"], "interrupted")
        stored = ladder.runs(db)
        self.assertGreaterEqual(len(stored), 20)
        self.assertLess(len(stored), 10080)
        self.assertTrue((stored["status"] == "reached").all())
        # Resumable: the rest runs, and the experiment is done with every point once.
        again = ladder.sweep(SWEEP_L200, db=db, sweep=LONG, resume=True)
        self.assertEqual(again["status"], "done")
        self.assertEqual(again["already_stored"], len(stored))
        whole = ladder.runs(db)
        self.assertEqual(len(whole), 10080)
        self.assertEqual(sorted(whole["point_index"]), list(range(10080)))
        self.assertEqual(ladder.experiments(db).loc[0, "status"], "done")

    def test_python_s_handler_is_back_after_the_sweep(self):
        self.interrupted_sweep(self.path("a.db"))
        self.assertIs(signal.getsignal(signal.SIGINT), signal.default_int_handler)
        # The next sweep starts afresh: the signal of the last one does not stop it.
        s = ladder.sweep(SWEEP_L200, db=self.path("b.db"), sweep={"instance.alpha_deg": [1, 2]})
        self.assertEqual(s["status"], "done")
        with self.assertRaises(KeyboardInterrupt):
            os.kill(os.getpid(), signal.SIGINT)
            time.sleep(5)

    def test_a_program_s_own_handler_is_called(self):
        calls = []
        old = signal.signal(signal.SIGINT, lambda sig, frame: calls.append(sig))
        try:
            finished = threading.Event()

            def send():
                if finished.wait(60):
                    os.kill(os.getpid(), signal.SIGINT)

            timer = threading.Thread(target=send)
            timer.start()
            def on_progress(done, planned):
                if done >= 20:
                    finished.set()

            s = ladder.sweep(SWEEP_L200, db=self.path("own.db"), threads=1, sweep=LONG,
                             progress=on_progress)
            timer.join()
        finally:
            signal.signal(signal.SIGINT, old)
        self.assertEqual(calls, [signal.SIGINT])
        self.assertEqual(s["status"], "interrupted")
        self.assertTrue(s["interrupted"])
        self.assertFalse(s["cancelled"])


if __name__ == "__main__":
    unittest.main()
