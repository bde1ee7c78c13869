"""Bad input raises ladder.InputError (a ValueError) with the sentence `ladder` prints."""

import os
import unittest

import ladder
from common import CONFIGS, TempDirTest, cli

QUICK = os.path.join(CONFIGS, "quick.toml")
SWEEP_L200 = os.path.join(CONFIGS, "sweep-l200.toml")


def cli_error(*args):
    r = cli(*args, check=False)
    assert r.returncode == 2, (r.returncode, r.stderr)
    prefix = "ladder: error: "
    line = r.stderr.strip().splitlines()[-1]
    assert line.startswith(prefix), r.stderr
    return line[len(prefix):]


class Errors(TempDirTest):
    def assert_same_error(self, call, *cli_args):
        with self.assertRaises(ladder.InputError) as caught:
            call()
        self.assertEqual(str(caught.exception), cli_error(*cli_args))

    def test_the_exceptions_are_value_and_runtime_errors(self):
        self.assertTrue(issubclass(ladder.InputError, ValueError))
        self.assertTrue(issubclass(ladder.RuntimeFailure, RuntimeError))

    def test_an_unknown_parameter(self):
        self.assert_same_error(lambda: ladder.run(QUICK, set={"controller.plugin": "alg1"}),
                               "run", QUICK, "--set", "controller.plugin=alg1")

    def test_a_value_out_of_range(self):
        self.assert_same_error(lambda: ladder.run(QUICK, set=["controller.c=-1"]),
                               "run", QUICK, "--set", "controller.c=-1")

    def test_a_missing_config(self):
        missing = self.path("missing.toml")
        self.assert_same_error(lambda: ladder.run(missing), "run", missing)

    def test_malformed_toml(self):
        path = self.path("bad.toml")
        with open(path, "w") as f:
            f.write("name = \n")
        self.assert_same_error(lambda: ladder.run(path), "run", path)

    def test_a_bad_sweep_argument(self):
        db = self.path("x.db")
        self.assert_same_error(
            lambda: ladder.sweep(SWEEP_L200, db=db, sweep=["instance.alpha_deg=5:1:1"]),
            "run", SWEEP_L200, "--db", db, "--sweep", "instance.alpha_deg=5:1:1")
        self.assertFalse(os.path.exists(db))

    def test_a_db_that_cannot_be_used(self):
        self.assert_same_error(lambda: ladder.sweep(SWEEP_L200, db="/dev/null"),
                               "run", SWEEP_L200, "--db", "/dev/null")

    def test_a_refused_resume(self):
        db = self.path("none.db")
        self.assert_same_error(lambda: ladder.sweep(SWEEP_L200, db=db, resume=True),
                               "run", SWEEP_L200, "--db", db, "--resume")

    def test_a_bad_shard_and_a_bad_value(self):
        with self.assertRaisesRegex(ladder.InputError, "is not a shard"):
            ladder.sweep(SWEEP_L200, db=self.path("s.db"), shard="4/4")
        with self.assertRaisesRegex(TypeError, "config value"):
            ladder.run(QUICK, set={"controller.c": object()})


if __name__ == "__main__":
    unittest.main()
