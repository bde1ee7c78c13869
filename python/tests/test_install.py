"""`cmake --install` puts the package under <prefix>/lib/python3/dist-packages, where it imports
and finds the installed plugins (<prefix>/lib/ladder/plugins) without any setting."""

import json
import os
import subprocess
import sys
import unittest

from common import BUILD_DIR, TempDirTest

CMAKE = os.environ.get("CMAKE_COMMAND", "cmake")


class Install(TempDirTest):
    def test_the_installed_package_imports_and_finds_the_installed_plugins(self):
        prefix = self.path("prefix")
        subprocess.run([CMAKE, "--install", BUILD_DIR, "--prefix", prefix], check=True,
                       capture_output=True)
        site = os.path.join(prefix, "lib", "python3", "dist-packages")
        self.assertTrue(os.path.isfile(os.path.join(site, "ladder", "__init__.py")))
        env = {k: v for k, v in os.environ.items() if k != "LADDER_PLUGIN_PATH"}
        env["PYTHONPATH"] = site
        script = ("import json, ladder; r = ladder.run(%r); "
                  "print(json.dumps([ladder.__file__, ladder.search_path(), "
                  "[p['path'] for p in ladder.plugins()], r['steps']]))"
                  % os.path.join(prefix, "share", "ladder", "configs", "quick.toml"))
        out = subprocess.run([sys.executable, "-c", script], env=env, cwd=self.dir, check=True,
                             capture_output=True, text=True).stdout
        module, path, plugins, steps = json.loads(out)
        self.assertTrue(module.startswith(site), module)
        plugin_dir = os.path.join(prefix, "lib", "ladder", "plugins")
        self.assertEqual(path, [plugin_dir])
        self.assertTrue(plugins)
        self.assertTrue(all(p.startswith(plugin_dir) for p in plugins), plugins)
        self.assertEqual(steps, 405)


if __name__ == "__main__":
    unittest.main()
