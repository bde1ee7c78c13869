"""ladder.sweep(): a sweep into a results DB, as `ladder run CONFIG --db DB` writes it."""

import os
import sqlite3
import threading
import time
import unittest

import ladder
from common import CONFIGS, TempDirTest, cli_json

SWEEP_L200 = os.path.join(CONFIGS, "sweep-l200.toml")
# sweep-l200 at eight lengths: 2880 points, long enough (about 1 s on one thread) to stop midway.
LONGER = {"instance.L": "200:1600:200"}
# Columns of runs that measure or number rather than result.
NOT_COMPARED = {"id", "experiment_id", "wall_us"}


def runs_rows(db):
    c = sqlite3.connect(db)
    try:
        columns = [r[1] for r in c.execute("PRAGMA table_info(runs)")]
        kept = [col for col in columns if col not in NOT_COMPARED]
        rows = c.execute(f"SELECT {', '.join(kept)} FROM runs ORDER BY point_index").fetchall()
        return kept, rows
    finally:
        c.close()


class Sweep(TempDirTest):
    def test_the_db_holds_the_rows_the_cli_writes_for_the_same_config(self):
        cli_db, py_db = self.path("cli.db"), self.path("py.db")
        expected = cli_json("run", SWEEP_L200, "--db", cli_db, "--json", "--threads", "2",
                            "--sweep", "instance.alpha_deg=1:30:1")
        got = ladder.sweep(SWEEP_L200, db=py_db, threads=2, sweep={"instance.alpha_deg": "1:30:1"})
        for key in ("status", "points", "reached", "timeout", "error", "collision", "steps",
                    "threads", "experiment_id"):
            self.assertEqual(got[key], expected[key], key)
        self.assertEqual(got["points"], 120)
        self.assertEqual(got["status"], "done")
        self.assertEqual(got["db"], py_db)
        self.assertEqual(runs_rows(py_db), runs_rows(cli_db))

    def test_overrides_and_sweeps_as_lists_equal_the_cli_s(self):
        cli_db, py_db = self.path("cli.db"), self.path("py.db")
        cli_json("run", SWEEP_L200, "--db", cli_db, "--json", "--set", "world.k=5",
                 "--sweep", "instance.alpha_deg=10,20", "--sweep", "instance.L=200,400")
        ladder.sweep(SWEEP_L200, db=py_db, set=["world.k=5"],
                     sweep=["instance.alpha_deg=10,20", "instance.L=200,400"])
        self.assertEqual(runs_rows(py_db), runs_rows(cli_db))
        experiments = ladder.experiments(py_db)
        self.assertEqual(experiments.loc[0, "overrides"], '["world.k=5"]')
        self.assertEqual(ladder.experiments(py_db).loc[0, "config_sha256"],
                         ladder.experiments(cli_db).loc[0, "config_sha256"])

    def test_progress_is_called_with_increasing_counts_up_to_the_total(self):
        calls = []
        s = ladder.sweep(SWEEP_L200, db=self.path("p.db"), threads=1,
                         progress=lambda done, planned: calls.append((done, planned)))
        self.assertEqual(s["points"], 360)
        self.assertTrue(calls)
        self.assertTrue(all(planned == 360 for _, planned in calls), calls)
        dones = [d for d, _ in calls]
        self.assertEqual(dones, sorted(set(dones)), "counts strictly increase")
        self.assertEqual(dones[-1], 360)

    def test_progress_answering_false_stops_the_sweep_and_resume_finishes_it(self):
        db = self.path("stop.db")
        s = ladder.sweep(SWEEP_L200, db=db, threads=1, sweep=LONGER,
                         progress=lambda done, planned: done < 10)
        self.assertEqual(s["status"], "interrupted")
        self.assertTrue(s["cancelled"])
        self.assertLess(s["points"], 2880)
        self.assertEqual(ladder.experiments(db).loc[0, "status"], "interrupted")
        again = ladder.sweep(SWEEP_L200, db=db, sweep=LONGER, resume=True)
        self.assertEqual(again["status"], "done")
        self.assertEqual(again["already_stored"], s["points"])
        self.assertEqual(again["points"] + s["points"], 2880)
        self.assertEqual(len(ladder.runs(db)), 2880)

    def test_an_exception_of_progress_is_raised_once_the_finished_runs_are_stored(self):
        db = self.path("raise.db")

        def progress(done, planned):
            if done >= 5:
                raise ZeroDivisionError("stop here")

        with self.assertRaisesRegex(ZeroDivisionError, "stop here"):
            ladder.sweep(SWEEP_L200, db=db, threads=1, sweep=LONGER, progress=progress)
        e = ladder.experiments(db)
        self.assertEqual(e.loc[0, "status"], "interrupted")
        self.assertGreaterEqual(len(ladder.runs(db)), 5)
        self.assertLess(len(ladder.runs(db)), 2880)

    def test_the_gil_is_released_while_the_engine_runs(self):
        # A Python thread counts while the sweep runs: with the GIL held it could not count at all.
        count = 0
        running = threading.Event()
        stop = threading.Event()

        def counter():
            nonlocal count
            running.set()
            while not stop.is_set():
                count += 1

        t = threading.Thread(target=counter)
        t.start()
        running.wait()
        try:
            start = count
            began = time.monotonic()
            s = ladder.sweep(SWEEP_L200, db=self.path("gil.db"), threads=1,
                             sweep={"instance.L": "200:600:200"})
            elapsed = time.monotonic() - began
            during = count - start
        finally:
            stop.set()
            t.join()
        self.assertEqual(s["points"], 1080)
        self.assertGreater(elapsed, 0.05)
        self.assertGreater(during, 1000, f"the thread counted {during} in {elapsed:.2f} s")

    def test_labels_are_stored_with_the_experiment(self):
        db = self.path("labels.db")
        ladder.sweep(SWEEP_L200, db=db, tag="v1", note="a note",
                     sweep={"instance.alpha_deg": [1, 2]})
        e = ladder.experiments(db)
        self.assertEqual((e.loc[0, "tag"], e.loc[0, "note"]), ("v1", "a note"))


if __name__ == "__main__":
    unittest.main()
