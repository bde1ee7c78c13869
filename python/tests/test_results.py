"""A results DB as pandas DataFrames: the experiment's view with every swept key a column."""

import os
import sqlite3
import unittest

import pandas as pd

import ladder
from common import CONFIGS, TempDirTest, cli

SWEEP_L200 = os.path.join(CONFIGS, "sweep-l200.toml")


class Results(TempDirTest):
    def setUp(self):
        super().setUp()
        self.db = self.path("r.db")
        # Two experiments; the second records the runs at alpha = 1 degree.
        ladder.sweep(SWEEP_L200, db=self.db, sweep={"instance.alpha_deg": "1:5:1"})
        ladder.sweep(SWEEP_L200, db=self.db, sweep={"instance.alpha_deg": "1:3:1"},
                     set={"run.record": "instance.alpha_deg == 1"})

    def test_runs_have_every_swept_key_as_a_column(self):
        df = ladder.runs(self.db)
        self.assertIsInstance(df, pd.DataFrame)
        self.assertEqual(len(df), 12)  # the newest experiment: 4 controllers x 3 angles
        for column in ("controller", "instance.alpha_deg", "status", "steps", "ratio",
                       "optimal_time", "point_key"):
            self.assertIn(column, df.columns)
        self.assertEqual(sorted(df["instance.alpha_deg"].unique()), [1, 2, 3])
        self.assertEqual(list(df["point_index"]), list(range(12)))
        self.assertTrue((df["ratio"] > 1).all())
        first = ladder.runs(self.db, experiment=1)
        self.assertEqual(len(first), 20)

    def test_runs_equal_the_view_of_the_db(self):
        c = sqlite3.connect(self.db)
        expected = pd.read_sql("SELECT * FROM experiment_2 ORDER BY point_index", c)
        c.close()
        pd.testing.assert_frame_equal(ladder.runs(self.db, 2), expected)

    def test_experiments_and_a_name_for_the_newest_of_it(self):
        e = ladder.experiments(self.db)
        self.assertEqual(list(e["id"]), [1, 2])
        self.assertEqual(list(e["status"]), ["done", "done"])
        with ladder.open_db(self.db) as db:
            self.assertEqual(db.experiment_id("sweep-l200"), 2)
            self.assertEqual(len(db.table("run_summary")), 32)
            self.assertEqual(db.sql("SELECT count(*) AS n FROM runs").loc[0, "n"], 32)

    def test_trajectories_of_the_recorded_runs(self):
        df = ladder.runs(self.db)
        recorded = ladder.trajectories(self.db)
        at_one = df[df["instance.alpha_deg"] == 1]
        self.assertEqual(sorted(recorded["run_id"].unique()), sorted(at_one["run_id"]))
        run = at_one.iloc[0]
        states = ladder.trajectory(self.db, int(run["run_id"]))
        self.assertEqual(len(states), run["steps"] + 1)
        for column in ("t", "ax", "ay", "bx", "by", "sigma_a", "sigma_b"):
            self.assertIn(column, states.columns)
        unrecorded = int(df[df["instance.alpha_deg"] == 2].iloc[0]["run_id"])
        with self.assertRaisesRegex(ladder.InputError, "no recorded states"):
            ladder.trajectory(self.db, unrecorded)

    def test_the_cli_and_the_module_read_the_same_rows(self):
        out = cli("query", self.db, "SELECT count(*) FROM experiment_1", "--format", "csv").stdout
        self.assertEqual(out.splitlines()[-1], str(len(ladder.runs(self.db, 1))))

    def test_a_db_that_is_missing_or_not_a_results_db_is_refused(self):
        with self.assertRaisesRegex(ladder.InputError, "does not exist"):
            ladder.runs(self.path("missing.db"))
        other = self.path("other.db")
        c = sqlite3.connect(other)
        c.execute("CREATE TABLE t (x)")
        c.commit()
        c.close()
        with self.assertRaisesRegex(ladder.InputError, "not a results DB"):
            ladder.runs(other)
        with self.assertRaisesRegex(ladder.InputError, "no experiment 7"):
            ladder.runs(self.db, experiment=7)


if __name__ == "__main__":
    unittest.main()
