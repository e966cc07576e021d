"""A run's record as numpy arrays: one column per record.csv column, with its unit."""

import collections
import json

import numpy as np

from . import _armloop as _core

__all__ = ["Record", "Event", "Verdict"]

Event = collections.namedtuple("Event", "step t kind value joint")
Event.__doc__ = """One row of events.csv: the step, its time [s], the kind (payload, joint_lost,
handover, joint_live, ...), its value and its joint (1-based; 0 for the arm's)."""


class Verdict(collections.namedtuple("Verdict", "status exit_code problems allowed")):
    """What the run's exit code says (docs/faults.md, "Verdicts"): status ok | degraded |
    failed_expectations | diverged | failed | interrupted, the exit code `armloop run` gives it,
    why it is not ok, and what the scenario's `expect` allowed."""

    @property
    def ok(self):
        return self.status == "ok"

    @classmethod
    def of_summary(cls, summary):
        v = summary["verdict"]
        return cls(v["status"], int(v["exit_code"]), list(v.get("problems", [])),
                   list(v.get("allowed", [])))


def _columns(joint_count, with_sensitivity=False):
    files = json.loads(_core.record_columns_json(joint_count, with_sensitivity))["files"]
    return [f["columns"] for f in files]


class Record:
    """The rows of a record: ``record["q1"]`` is joint 1's angle per step, a numpy array (a view
    of ``record.data``, steps × columns, in record.csv's order). ``units[name]`` and
    ``meanings[name]`` are columns.json's; ``joint(j)`` gives joint j's columns without the
    number ("q", "qd", "u", "k1", ...)."""

    def __init__(self, data, columns):
        self.data = data
        self.data.setflags(write=False)
        self.columns = [c["name"] for c in columns]
        self.units = {c["name"]: c["unit"] for c in columns}
        self.meanings = {c["name"]: c["meaning"] for c in columns}
        self._joint = {c["name"]: int(c.get("joint", 0)) for c in columns}
        self._index = {name: i for i, name in enumerate(self.columns)}
        if data.shape[1] != len(self.columns):
            raise ValueError(f"{data.shape[1]} values per row, {len(self.columns)} columns")

    @classmethod
    def of_rows(cls, rows, joint_count):
        return cls(rows, _columns(joint_count)[0])

    @property
    def joint_count(self):
        return max(self._joint.values())

    def __len__(self):
        return self.data.shape[0]

    def __contains__(self, name):
        return name in self._index

    def keys(self):
        return list(self.columns)

    def __getitem__(self, name):
        try:
            return self.data[:, self._index[name]]
        except KeyError:
            raise KeyError(f"no column {name!r}; the record has {', '.join(self.columns)}") from None

    def joint(self, j):
        """Joint j's (1-based) columns, named without the number: {"q": ..., "k1": ...}."""
        if not 1 <= j <= self.joint_count:
            raise IndexError(f"joint {j}: the record has joints 1..{self.joint_count}")
        suffix = str(j)
        return {
            name[: -len(suffix)].rstrip("_"): self[name]
            for name in self.columns
            if self._joint[name] == j
        }

    def error(self, j):
        """Joint j's tracking error ε = q − q_d [rad] (eq. 3's sign)."""
        return self[f"q{j}"] - self[f"qd{j}"]

    def to_pandas(self):
        """A pandas DataFrame of the columns (units in ``df.attrs["units"]``); needs pandas."""
        try:
            import pandas as pd
        except ImportError:
            raise ImportError(
                "Record.to_pandas needs pandas (Debian: apt-get install python3-pandas)"
            ) from None
        df = pd.DataFrame(np.array(self.data), columns=self.columns)
        df.attrs["units"] = dict(self.units)
        return df

    def __repr__(self):
        return f"Record({len(self)} steps, {self.joint_count} joints, {len(self.columns)} columns)"
