"""What the tests of the Python module share: the build tree, the CLI, small configs."""

import json
import os
import subprocess
import tempfile
import unittest

BUILD_DIR = os.environ["LADDER_BUILD_DIR"]
SOURCE_DIR = os.environ["LADDER_SOURCE_DIR"]
CLI = os.path.join(BUILD_DIR, "bin", "ladder")
CONFIGS = os.path.join(SOURCE_DIR, "configs")


def cli(*args, check=True):
    """Runs the ladder executable of the build tree; returns the CompletedProcess."""
    r = subprocess.run([CLI, *args], capture_output=True, text=True)
    if check and r.returncode != 0:
        raise AssertionError(f"ladder {' '.join(args)} exited {r.returncode}: {r.stderr}")
    return r


def cli_json(*args):
    return json.loads(cli(*args).stdout)


# Explicit points, so that the goals are known: a ladder of length 100 carried from x = 0 to 300.
EXPLICIT = """
name = "explicit"

[world]
plugin = "ideal_spring"
k = 10.0

[controller]
plugin = "alg2"
c = 0.5

[solver]
plugin = "chen_optimal"

[instance]
ladder_length = 100.0
a_start = [0.0, 100.0]
b_start = [0.0, 0.0]
a_goal = [300.0, 100.0]
b_goal = [300.0, 0.0]
"""


class TempDirTest(unittest.TestCase):
    """A test with a folder of its own (self.dir), removed afterwards."""

    def setUp(self):
        self._tmp = tempfile.TemporaryDirectory(prefix="ladder-python-")
        self.dir = self._tmp.name

    def tearDown(self):
        self._tmp.cleanup()

    def path(self, name):
        return os.path.join(self.dir, name)
