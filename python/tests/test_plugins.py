"""ladder.plugins() and ladder.search_path()."""

import os
import shutil
import tempfile
import unittest

import ladder
from common import BUILD_DIR, cli_json


class Plugins(unittest.TestCase):
    def test_lists_the_plugins_of_the_build_tree_with_their_schemas(self):
        found = ladder.plugins()
        names = {(p["kind"], p["name"]) for p in found}
        for expected in [("controller", "alg1"), ("controller", "alg2"), ("world", "ideal_spring"),
                         ("solver", "chen_optimal")]:
            self.assertIn(expected, names)
        alg1 = next(p for p in found if p["name"] == "alg1")
        self.assertEqual(alg1["params"][0]["name"], "s")
        self.assertEqual(alg1["params"][0]["type"], "double")
        self.assertEqual(alg1["params"][0]["default"], 3.0)
        for key in ("min", "max", "doc"):
            self.assertIn(key, alg1["params"][0])
        for p in found:
            self.assertTrue(p["path"].startswith(os.path.join(BUILD_DIR, "lib", "ladder", "plugins")))

    def test_equals_the_listing_of_ladder_plugins_json(self):
        self.assertEqual(ladder.plugins(), cli_json("plugins", "--json"))

    def test_keeps_one_kind(self):
        solvers = ladder.plugins(kind="solver")
        self.assertTrue(solvers)
        self.assertTrue(all(p["kind"] == "solver" for p in solvers))

    def test_search_path_is_plugin_path_then_the_environment_then_the_build_tree(self):
        old = os.environ.get("LADDER_PLUGIN_PATH")
        os.environ["LADDER_PLUGIN_PATH"] = "/nonexistent/a:/nonexistent/b"
        try:
            path = ladder.search_path(["/nonexistent/first"])
        finally:
            if old is None:
                del os.environ["LADDER_PLUGIN_PATH"]
            else:
                os.environ["LADDER_PLUGIN_PATH"] = old
        self.assertEqual(path, ["/nonexistent/first", "/nonexistent/a", "/nonexistent/b",
                                os.path.join(BUILD_DIR, "lib", "ladder", "plugins")])

    def test_a_folder_given_first_shadows_the_build_tree(self):
        build = os.path.join(BUILD_DIR, "lib", "ladder", "plugins")
        with tempfile.TemporaryDirectory(prefix="ladder-python-") as folder:
            shutil.copy(os.path.join(build, "alg1.so"), folder)
            found = ladder.plugins(plugin_path=folder)
        alg1 = next(p for p in found if p["name"] == "alg1")
        self.assertEqual(alg1["path"], os.path.join(folder, "alg1.so"))
        self.assertEqual([c["path"] for c in alg1["shadowed"]], [os.path.join(build, "alg1.so")])


if __name__ == "__main__":
    unittest.main()
