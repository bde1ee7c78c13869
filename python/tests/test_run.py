"""ladder.run(): one instance, its summary as `ladder run --json` gives it, its trajectory."""

import os
import unittest

import numpy as np

import ladder
from common import CONFIGS, EXPLICIT, TempDirTest, cli_json


def without_wall_time(summary):
    return {k: v for k, v in summary.items() if k not in ("wall_us", "trajectory", "optimal")}


class Run(TempDirTest):
    def test_equals_ladder_run_json_for_the_same_config(self):
        quick = os.path.join(CONFIGS, "quick.toml")
        expected = cli_json("run", quick, "--json")
        got = ladder.run(quick)
        self.assertEqual(without_wall_time(got), without_wall_time(expected))
        self.assertEqual(got["steps"], 405)

    def test_overrides_equal_those_of_set(self):
        quick = os.path.join(CONFIGS, "quick.toml")
        expected = cli_json("run", quick, "--json", "--set", "controller.c=0",
                            "--set", "instance.L=200", "--set", "instance.alpha_deg=1")
        as_dict = ladder.run(quick, set={"controller.c": 0, "instance.L": 200.0,
                                         "instance.alpha_deg": 1})
        as_list = ladder.run(quick, set=["controller.c=0", "instance.L=200",
                                         "instance.alpha_deg=1"])
        self.assertEqual(without_wall_time(as_dict), without_wall_time(expected))
        self.assertEqual(without_wall_time(as_list), without_wall_time(expected))

    def test_text_runs_as_the_file_of_that_text(self):
        path = self.path("explicit.toml")
        with open(path, "w") as f:
            f.write(EXPLICIT)
        self.assertEqual(without_wall_time(ladder.run(EXPLICIT)),
                         without_wall_time(cli_json("run", path, "--json")))

    def test_the_trajectory_has_a_state_per_step_and_ends_at_the_goal(self):
        r = ladder.run(EXPLICIT, record=True)
        self.assertEqual(r["status"], "reached")
        traj = r["trajectory"]
        n = r["steps"] + 1
        self.assertEqual(traj["t"].shape, (n,))
        self.assertEqual(traj["positions"].shape, (n, 2, 2))
        self.assertEqual(traj["ends"].shape, (n, 2, 2))
        self.assertEqual(traj["sigma"].shape, (n, 2))
        self.assertEqual(traj["t"][0], 0.0)
        self.assertEqual(traj["t"][-1], r["steps"] * r["params"]["run"]["dt"])
        tolerance = r["params"]["run"]["tolerance"]
        np.testing.assert_allclose(traj["positions"][0], [[0, 100], [0, 0]], atol=1e-9)
        errors = np.linalg.norm(traj["positions"][-1] - np.array([[300, 100], [300, 0]]), axis=1)
        self.assertTrue(np.all(errors <= tolerance), errors)
        np.testing.assert_allclose(errors, [r["final_error_a"], r["final_error_b"]], rtol=1e-12)
        self.assertAlmostEqual(traj["sigma"].max(), r["max_sigma"], places=9)
        # The optimal motion: from the start to the goal in the optimal time.
        opt = r["optimal"]
        self.assertEqual(opt["positions"].shape, (len(opt["t"]), 2, 2))
        self.assertAlmostEqual(opt["t"][-1], r["optimal_time"], places=9)
        np.testing.assert_allclose(opt["positions"][-1], [[300, 100], [300, 0]], atol=1e-6)

    def test_recording_changes_no_number(self):
        recorded = ladder.run(EXPLICIT, record=True)
        plain = ladder.run(EXPLICIT, record=False)
        self.assertIsNone(plain["trajectory"])
        self.assertIsNone(plain["optimal"])
        self.assertEqual(without_wall_time(recorded), without_wall_time(plain))

    def test_a_config_with_a_sweep_is_refused(self):
        with self.assertRaisesRegex(ladder.InputError, r"ladder\.sweep\(\)"):
            ladder.run(os.path.join(CONFIGS, "sweep-l200.toml"))


if __name__ == "__main__":
    unittest.main()
