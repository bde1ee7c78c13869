"""A results DB as pandas DataFrames (docs/results-db.md; docs/python.md).

Every function opens the DB read-only. `runs` reads the experiment's view experiment_<id>: one row
per run, every swept key its own column ("instance.alpha_deg", "controller.c"; a swept table such
as controller as its JSON), then the outcomes (status, steps, optimal_time, ratio, ...).
"""

import os
import pathlib
import sqlite3

import pandas as pd

from ._ladder import InputError


class ResultsDb:
    """An open results DB (read-only). Use as a context manager, or close()."""

    def __init__(self, path):
        self.path = os.fspath(path)
        if not os.path.exists(self.path):
            raise InputError(f"the results DB '{self.path}' does not exist; give the --db of a "
                             "sweep (ladder.sweep(..., db=...))")
        if not os.path.isfile(self.path):
            raise InputError(f"the results DB '{self.path}' is not a regular file; give the path "
                             "of a results DB")
        uri = pathlib.Path(self.path).absolute().as_uri() + "?mode=ro"
        self.connection = sqlite3.connect(uri, uri=True)
        try:
            names = {r[0] for r in self.connection.execute(
                "SELECT name FROM sqlite_master WHERE type IN ('table', 'view')")}
        except sqlite3.DatabaseError as e:
            self.connection.close()
            raise InputError(f"the results DB '{self.path}' is not an SQLite DB ({e}); give the "
                             "path of a results DB") from None
        if not {"experiments", "runs", "meta"} <= names:
            self.connection.close()
            raise InputError(f"'{self.path}' is an SQLite DB but not a results DB of ladder (it "
                             "has no experiments, runs and meta tables)")
        self._names = names

    def close(self):
        self.connection.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def sql(self, query, params=()):
        """The rows of one SQL statement as a DataFrame."""
        return pd.read_sql_query(query, self.connection, params=params)

    def table(self, name):
        """A whole table or view (runs, plugins, robot_metrics, run_summary, ...)."""
        if name not in self._names:
            raise InputError(f"the results DB '{self.path}' has no table or view '{name}'; it has "
                             + ", ".join(sorted(self._names)))
        return self.sql(f'SELECT * FROM "{name}"')

    def experiments(self):
        """The experiments table: one row per sweep run into the DB (id, name, status, ...)."""
        return self.sql("SELECT * FROM experiments ORDER BY id")

    def experiment_id(self, experiment=None):
        """The id of `experiment` (an id, or a name: its newest), or of the newest experiment."""
        if experiment is None:
            row = self.connection.execute("SELECT max(id) FROM experiments").fetchone()
            what = "no experiment"
        elif isinstance(experiment, str):
            row = self.connection.execute("SELECT max(id) FROM experiments WHERE name = ?",
                                          (experiment,)).fetchone()
            what = f"no experiment named '{experiment}'"
        else:
            row = self.connection.execute("SELECT id FROM experiments WHERE id = ?",
                                          (int(experiment),)).fetchone()
            what = f"no experiment {experiment}"
        if row is None or row[0] is None:
            raise InputError(f"the results DB '{self.path}' holds {what}; "
                             "ladder.experiments(db) lists those it holds")
        return int(row[0])

    def runs(self, experiment=None):
        """One row per run of the experiment (default: the newest), from its view
        experiment_<id>: run_id, point_index, point_key, every swept key as its own column, then
        controller, world, solver, status, reached, steps, optimal_time, ratio, ... (the view's
        columns, docs/results-db.md)."""
        eid = self.experiment_id(experiment)
        view = f"experiment_{eid}"
        if view not in self._names:
            raise InputError(f"the results DB '{self.path}' has no view {view} (a DB of schema "
                             "version older than 4); run `ladder migrate` on it")
        return self.sql(f'SELECT * FROM "{view}" ORDER BY point_index')

    def trajectories(self, run_id=None, experiment=None):
        """The recorded states (table trajectories: run_id, t, ax, ay, bx, by, eax, eay, ebx,
        eby, sigma_a, sigma_b) of one run, of a list of runs, or of every recorded run of the
        experiment (default: the newest), ordered by run and time."""
        if run_id is None:
            eid = self.experiment_id(experiment)
            return self.sql("SELECT t.* FROM trajectories t JOIN runs r ON r.id = t.run_id "
                            "WHERE r.experiment_id = ? ORDER BY t.run_id, t.t", (eid,))
        ids = [int(run_id)] if not isinstance(run_id, (list, tuple)) else [int(i) for i in run_id]
        marks = ", ".join("?" for _ in ids)
        return self.sql(f"SELECT * FROM trajectories WHERE run_id IN ({marks}) "
                        "ORDER BY run_id, t", ids)

    def trajectory(self, run_id):
        """The recorded states of one run (as trajectories(run_id)); an error if it has none."""
        df = self.trajectories(run_id)
        if df.empty:
            raise InputError(f"run {run_id} of the results DB '{self.path}' has no recorded "
                             "states; [run] record chooses the runs that keep them")
        return df


def open_db(path):
    """The results DB at `path`, opened read-only (a ResultsDb: runs(), experiments(),
    trajectories(), trajectory(), table(), sql())."""
    return ResultsDb(path)


def runs(db, experiment=None):
    """ResultsDb.runs of the DB at path `db`: every swept key its own column."""
    with ResultsDb(db) as d:
        return d.runs(experiment)


def experiments(db):
    """The experiments table of the DB at path `db`."""
    with ResultsDb(db) as d:
        return d.experiments()


def trajectories(db, run_id=None, experiment=None):
    """ResultsDb.trajectories of the DB at path `db`."""
    with ResultsDb(db) as d:
        return d.trajectories(run_id, experiment)


def trajectory(db, run_id):
    """ResultsDb.trajectory of the DB at path `db`."""
    with ResultsDb(db) as d:
        return d.trajectory(run_id)


def table(db, name):
    """A whole table or view of the DB at path `db`."""
    with ResultsDb(db) as d:
        return d.table(name)
