"""Sweeps: a grid of scenario changes run in-process on every core, one table row per point."""

import itertools
import json
import re
import sys

from . import _armloop as _core
from .errors import RunDirError, ScenarioError
from .run import _as_scenario, _progress_bar

__all__ = ["sweep", "SweepTable"]


class SweepTable:
    """One row per grid point: the point's values by field path, then "verdict", then per joint j
    rms_error_j [rad], max_abs_error_after_transient_j [rad], max_abs_torque_j [N·m] and
    torque_total_variation_j [N·m] (summary.json's joints[]), and "summary" (the whole summary
    dict)."""

    def __init__(self, rows, fields):
        self.rows = rows
        self.fields = fields

    def __len__(self):
        return len(self.rows)

    def __iter__(self):
        return iter(self.rows)

    def __getitem__(self, i):
        return self.rows[i]

    def column(self, name):
        """The column as a numpy array; None where a point's row lacks it (a list grid's point
        that left that field alone). KeyError for a name no row has."""
        import numpy as np

        if not any(name in r for r in self.rows):
            raise KeyError(f"no column {name!r}; the table has {', '.join(self.columns())}")
        return np.array([r.get(name) for r in self.rows])

    def columns(self):
        """Every row's keys but "summary", in first-seen order (list grids may differ by row)."""
        keys = dict.fromkeys(self.fields)
        for r in self.rows:
            keys.update(dict.fromkeys(k for k in r if k != "summary"))
        return list(keys)

    def to_pandas(self):
        try:
            import pandas as pd
        except ImportError:
            raise ImportError(
                "SweepTable.to_pandas needs pandas (Debian: apt-get install python3-pandas)"
            ) from None
        return pd.DataFrame([{k: v for k, v in r.items() if k != "summary"} for r in self.rows])

    def __str__(self):
        cols = self.columns()
        cells = [[_cell(r.get(c, "")) for c in cols] for r in self.rows]
        widths = [max([len(c)] + [len(row[i]) for row in cells]) for i, c in enumerate(cols)]
        lines = ["  ".join(c.rjust(w) for c, w in zip(cols, widths))]
        lines += ["  ".join(v.rjust(w) for v, w in zip(row, widths)) for row in cells]
        return "\n".join(lines)


def _cell(v):
    return f"{v:.4g}" if isinstance(v, float) else str(v)


_JOINT_KEYS = ["rms_error", "max_abs_error_after_transient", "max_abs_torque",
               "torque_total_variation"]


def _number(v):
    return float("nan") if v is None else float(v)


def sweep(base, grid, *, workers=0, progress=None):
    """Runs every point of the grid in-process on `workers` threads (0: every core).

    ``grid`` is {field path: [values]} (the Cartesian product of them all) or a list of
    {field path: value} dicts (each one point). Every point is validated (its controllers built)
    before any runs: a bad one raises ScenarioError naming its field and the point. ``progress``:
    True, a callable(done, total) called as the count of finished points grows, False or None.
    Ctrl-C (KeyboardInterrupt) starts no more points and is raised once the running ones end.
    Returns a SweepTable, in the grid's order; the same table whatever ``workers`` is."""
    sc = _as_scenario(base)
    if isinstance(grid, dict):
        fields = list(grid)
        for field, values in grid.items():
            if isinstance(values, (str, bytes, dict)) or not hasattr(values, "__iter__"):
                raise TypeError(f"sweep(): grid[{field!r}]: a list of values, not {values!r}")
        points = [dict(zip(fields, values)) for values in itertools.product(*grid.values())]
    else:
        points = [dict(p) for p in grid]
        fields = list(dict.fromkeys(k for p in points for k in p))
    scenarios = []
    for i, p in enumerate(points):
        try:
            scenarios.append(sc.copy().update(p))
        except ScenarioError as e:
            raise ScenarioError(f"{e} (grid point {i}: {p})") from None
    if progress is None:
        progress = sys.stderr.isatty()
    callback = _progress_bar if progress is True else (progress or None)
    shown = [None]

    def changed(done, total):  # the pool reports every 100 ms; the callback sees each count once
        if done != shown[0]:
            shown[0] = done
            callback(done, total)

    try:
        summaries = _core.run_many([(s.text, s.path) for s in scenarios], workers,
                                   changed if callback else None)
    except RunDirError as e:  # a run that failed once running: "run I: why"
        m = re.match(r"^run (\d+): (.*)$", str(e), re.S)
        if not m:
            raise
        i = int(m.group(1))
        raise RunDirError(f"grid point {i} ({points[i]}): {m.group(2)}") from None
    rows = []
    for point, text in zip(points, summaries):
        s = json.loads(text)
        row = dict(point)
        row["verdict"] = s["verdict"]["status"]
        for j, joint in enumerate(s["joints"], start=1):
            for key in _JOINT_KEYS:
                row[f"{key}_{j}"] = _number(joint[key])
        row["summary"] = s
        rows.append(row)
    return SweepTable(rows, fields)
