"""ladder: run the experiment engine from Python (docs/python.md).

    import ladder
    ladder.plugins()                                   # plugins with their parameter schemas
    r = ladder.run("configs/quick.toml", record=True)  # one instance: summary + trajectory arrays
    s = ladder.sweep("configs/sweep-l200.toml", db="results/l200.db", progress=print)
    df = ladder.runs("results/l200.db")                # one row per run, swept keys as columns

The engine runs with the GIL released. Errors of the input raise ladder.InputError (a ValueError),
failures of the work ladder.RuntimeFailure (a RuntimeError), with the engine's own sentences.
"""

import os
import threading
import warnings as _warnings
import json as _json

from . import _convert
from . import _paths
from ._ladder import InputError, RuntimeFailure
from . import _ladder
from .results import experiments, open_db, runs, table, trajectories, trajectory

__all__ = [
    "InputError",
    "RuntimeFailure",
    "experiments",
    "open_db",
    "plugins",
    "run",
    "runs",
    "search_path",
    "sweep",
    "table",
    "trajectories",
    "trajectory",
]

_PACKAGE_DIR = os.path.dirname(os.path.abspath(__file__))


def _default_plugin_dir():
    """The plugin folder of this build tree or install (beside the package, see _paths.py)."""
    return os.path.normpath(os.path.join(_PACKAGE_DIR, _paths.PLUGIN_DIR))


def _warn(messages):
    for m in messages:
        _warnings.warn("ladder: " + m, RuntimeWarning, stacklevel=3)


def search_path(plugin_path=None):
    """The plugin folders searched, in order: plugin_path (one folder or a list), then
    LADDER_PLUGIN_PATH (colon-separated), then the plugin folder of this build tree or install."""
    return _ladder.search_path(_convert.plugin_path(plugin_path), _default_plugin_dir())


def plugins(plugin_path=None, kind=None):
    """The plugins on the search path, as `ladder plugins --json` lists them: a list of dicts with
    kind, name, version, description, path, build, scenes, params (each parameter's name, type,
    default, min, max (not for strings) and doc) and shadowed (other copies further on the
    path). `kind` ("controller", "world" or "solver") keeps those of one kind."""
    listing = _json.loads(_ladder.plugins(_convert.plugin_path(plugin_path), _default_plugin_dir()))
    _warn(listing["warnings"])
    found = listing["plugins"]
    if kind is not None:
        found = [p for p in found if p["kind"] == kind]
    return found


def run(config, set=None, record=True, plugin_path=None):
    """Runs one instance of a config without [sweep], as `ladder run CONFIG --json`.

    config: a path (str or os.PathLike), or the TOML text itself.
    set: overrides, a dict {"controller.c": 0.5} or a list of "key=value" strings (--set).
    record: keep the visited states (and the optimal motion) as numpy arrays.

    Returns the summary dict `ladder run --json` prints (status, steps, reached, max_sigma, ...,
    optimal_time and ratio with a [solver], params: every resolved setting) with:
      trajectory: None without record; else a dict of numpy arrays over the n = steps + 1
        visited states: t (n,), positions (n, robots, 2), ends (n, robots, 2: each robot's end of
        the ladder, its attachment point), sigma (n, robots, in percent);
      optimal: the optimal motion of a run whose solver solved the instance (t (m,),
        positions (m, 2, 2)), else None.
    A run that ends with an error has status "error" and the message in "error".
    """
    text, source = _convert.config_source(config)
    summary, traj, optimal = _ladder.run(text, source, _convert.overrides(set),
                                         _convert.plugin_path(plugin_path),
                                         _default_plugin_dir(), bool(record))
    result = _json.loads(summary)
    _warn(result.pop("warnings"))
    result["trajectory"] = traj
    result["optimal"] = optimal
    return result


def _shard(shard):
    if shard is None:
        return 0, 1
    if isinstance(shard, str):
        parts = shard.split("/")
        if len(parts) == 2 and all(p.isdigit() for p in parts):
            shard = (int(parts[0]), int(parts[1]))
    if (isinstance(shard, tuple) and len(shard) == 2 and all(isinstance(v, int) for v in shard)
            and 0 <= shard[0] < shard[1] < 2**32):
        return shard
    raise InputError(f"shard {shard!r} is not a shard; give (I, N) or 'I/N' with 0 <= I < N, "
                     "e.g. shard='0/4' for the first of four")


def sweep(config, db=None, set=None, sweep=None, threads=0, progress=None, tag=None, note=None,
          resume=False, shard=None, plugin_path=None):
    """Runs every point of a config's sweep into a results DB, as `ladder run CONFIG --db DB`.

    config: a path or the TOML text (as for run()); db: the results DB (default
    results/<name>.db); set: overrides (as for run()); sweep: more axes, a dict
    {"instance.alpha_deg": "1:90:1", "controller.c": [0.25, 0.5]} or a list of "KEY=VALUES"
    strings (--sweep); threads: 0 for every core; tag, note: the experiment's labels; resume:
    continue the newest experiment of this name in the DB (--resume); shard: (I, N) or "I/N".

    progress: called as progress(done, planned) while the sweep runs (from another thread, with
    the GIL held, about every 0.1 s and once at the end); returning False, or raising, stops the
    sweep as Ctrl-C does (what it raises is raised here). progress=True draws the CLI's progress
    line on stderr instead.

    Ctrl-C (SIGINT) or SIGTERM, when the sweep runs on the main thread, stops it as `ladder run`
    does: the runs in flight stop at their next step, every finished run is stored, the
    experiment is marked interrupted (resume=True continues it), then KeyboardInterrupt is raised
    (for SIGTERM, Python's own handling of it). A second signal stores what is finished and ends
    the process at once, as the CLI does.

    Returns a dict: db, experiment_id, status ("done" or "interrupted"), points (run by this
    call), planned, reached, timeout, error, collision, steps, threads, wall_s, already_stored,
    interrupted, cancelled (progress stopped it).
    """
    text, source = _convert.config_source(config)
    shard_index, shard_count = _shard(shard)
    callback = None
    line = False
    if progress is True:
        line = True
    elif progress is not None and progress is not False:
        if not callable(progress):
            raise TypeError("progress is a callable progress(done, planned), True or None")
        callback = progress
    on_main = threading.current_thread() is threading.main_thread()
    summary = _ladder.sweep(text, source, _convert.overrides(set), _convert.sweeps(sweep),
                            _convert.plugin_path(plugin_path), _default_plugin_dir(),
                            "" if db is None else os.fspath(db), int(threads), bool(resume),
                            tag or "", note or "", shard_index, shard_count, callback, line,
                            on_main)
    result = _json.loads(summary)
    _warn(result.pop("warnings"))
    return result
