"""Executes a notebook as `jupyter nbconvert --to notebook --execute` does, in a folder of its own
(its kernel is this interpreter, its output and Jupyter's files stay in that folder), and fails
when a cell raises. Usage: run_notebook.py NOTEBOOK.ipynb"""

import json
import os
import subprocess
import sys
import tempfile


def main():
    notebook = os.path.abspath(sys.argv[1])
    with tempfile.TemporaryDirectory(prefix="ladder-notebook-") as folder:
        kernels = os.path.join(folder, "jupyter", "kernels", "ladder-test")
        os.makedirs(kernels)
        with open(os.path.join(kernels, "kernel.json"), "w") as f:
            json.dump({"argv": [sys.executable, "-m", "ipykernel_launcher", "-f",
                                "{connection_file}"],
                       "display_name": "ladder test", "language": "python"}, f)
        env = dict(os.environ,
                   JUPYTER_PATH=os.path.join(folder, "jupyter"),
                   JUPYTER_CONFIG_DIR=os.path.join(folder, "config"),
                   JUPYTER_RUNTIME_DIR=os.path.join(folder, "runtime"),
                   IPYTHONDIR=os.path.join(folder, "ipython"),
                   MPLCONFIGDIR=os.path.join(folder, "matplotlib"),
                   MPLBACKEND="Agg",
                   PYDEVD_DISABLE_FILE_VALIDATION="1")
        out = os.path.join(folder, "executed.ipynb")
        r = subprocess.run([sys.executable, "-m", "nbconvert", "--to", "notebook", "--execute",
                            "--ExecutePreprocessor.kernel_name=ladder-test",
                            "--ExecutePreprocessor.timeout=240", "--output", out, notebook],
                           cwd=folder, env=env)
        if r.returncode != 0:
            sys.exit(f"run_notebook.py: executing {notebook} failed (exit {r.returncode})")
        with open(out) as f:
            executed = json.load(f)
        code = [c for c in executed["cells"] if c["cell_type"] == "code"]
        errors = [o for c in code for o in c.get("outputs", []) if o.get("output_type") == "error"]
        if errors or not all(c.get("execution_count") for c in code):
            sys.exit(f"run_notebook.py: {notebook}: a cell failed or did not run")
        print(f"run_notebook.py: {notebook}: {len(code)} code cells ran")


if __name__ == "__main__":
    main()
