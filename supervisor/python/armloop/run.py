"""Runs: made in-process (the C++ reference loop, as `armloop run --mode inprocess`), or read
back from any run directory."""

import csv
import json
import os
import stat
import sys

import numpy as np

from . import _armloop as _core
from .errors import RunDirError
from .record import Event, Record, Verdict, _columns
from .scenario import Scenario

__all__ = ["Run", "run", "read_run"]


class Run:
    """A run: ``summary`` (summary.json as a dict, its keys docs/interfaces.md's; None for an
    interrupted run that `armloop recover` has not summarized), ``verdict``, ``record``
    (Record), ``events`` (list of Event), ``sensitivity`` (in-process probe: Record of t and
    sens_true per joint, or None), ``dir`` (the run directory, or None), ``mode`` and
    ``scenario`` (its name)."""

    def __init__(self, *, record, events, summary, verdict, dir=None, mode=None, scenario=None,
                 sensitivity=None, complete=None, samples_lost=None):
        self.record = record
        self.events = events
        self.summary = summary
        self.verdict = verdict
        self.dir = dir
        self.mode = mode if mode is not None else (summary or {}).get("mode")
        self.scenario = scenario if scenario is not None else (summary or {}).get("scenario")
        self.sensitivity = sensitivity
        self.complete = complete if complete is not None else bool((summary or {}).get("complete"))
        self.samples_lost = (samples_lost if samples_lost is not None
                             else int((summary or {}).get("samples_lost", 0)))

    @property
    def exit_code(self):
        return self.verdict.exit_code

    def joint_metrics(self, j):
        """summary.json's joints[j-1]: rms_error [rad], max_abs_error_after_transient, ..."""
        if self.summary is None:
            raise RunDirError(f"{self.dir}: no summary.json (an interrupted run): `armloop "
                              "recover` writes it")
        return self.summary["joints"][j - 1]

    def to_pandas(self):
        return self.record.to_pandas()

    def __repr__(self):
        where = f" in {self.dir}" if self.dir else ""
        return (f"Run({self.scenario!r}, {self.mode}, {len(self.record)} steps, verdict "
                f"{self.verdict.status}{where})")


def _events(rows):
    return [Event(int(s), float(t), k, float(v), int(j)) for s, t, k, v, j in rows]


def _progress_bar(step, steps):
    done = step * 30 // max(steps, 1)
    sys.stderr.write(f"\r[{'#' * done}{'.' * (30 - done)}] step {step}/{steps}")
    if step >= steps:
        sys.stderr.write("\n")
    sys.stderr.flush()


def _as_scenario(scenario):
    if isinstance(scenario, Scenario):
        return scenario
    if isinstance(scenario, dict):
        return Scenario.from_dict(scenario)
    return Scenario.load(os.fspath(scenario))


def run(scenario, out=None, *, mode="inprocess", seed=None, figures=False, probe=True,
        progress=None, print_summary=False, **distributed):
    """Runs a scenario (a Scenario, a file's path or a dict) and returns its Run.

    mode "inprocess" (the default): the reference loop in this process, the same controllers and
    metrics as `armloop run --mode inprocess`; with ``out`` the run directory is written (its
    record byte for byte the CLI's), without it nothing is. mode "lockstep" or "freerun": a
    distributed run through the launcher (see armloop.run_distributed; ``out`` then defaults to
    runs/<name>). ``seed`` replaces the scenario's (as --seed); ``probe=False`` skips the
    analysis-only finite difference (as --no-sensitivity-probe); ``progress``: True for a bar on stderr, a
    callable(step, steps), or None (a bar when stderr is a terminal). Ctrl-C abandons the run
    (KeyboardInterrupt; nothing written)."""
    if mode != "inprocess":
        from .distributed import run_distributed

        if not probe:
            raise TypeError("run(): probe=False: for in-process runs only (distributed runs have "
                            "no probe)")
        return run_distributed(scenario, out, mode=mode, seed=seed, figures=figures,
                               progress=progress, print_summary=print_summary, **distributed)
    if distributed:
        raise TypeError(f"run(): {', '.join(distributed)}: for distributed modes only")
    if figures and not out:
        raise ValueError("run(): figures=True needs out (the figures go into the run directory)")
    sc = _as_scenario(scenario)
    if progress is None:
        progress = sys.stderr.isatty()
    callback = _progress_bar if progress is True else (progress or None)
    reported = [None]

    def tracked(step, steps):  # every tenth of the steps, from the C++ loop
        reported[0] = step
        callback(step, steps)

    r = _core.run_inprocess(sc.text, sc.path, seed, os.fspath(out) if out else "", figures,
                            probe, print_summary, tracked if callback else None)
    if callback and reported[0] != len(r["rows"]):  # the last step, once
        callback(len(r["rows"]), sc.steps)
    if callback is _progress_bar and len(r["rows"]) < sc.steps:
        sys.stderr.write("\n")  # the bar's line, ended by a run that stopped short
    summary = json.loads(r["summary_json"])
    n = r["joint_count"]
    sens = None
    if r["sensitivity"] is not None:
        sens = Record(r["sensitivity"], _columns(n, True)[1])
    return Run(record=Record.of_rows(r["rows"], n), events=_events(r["events"]), summary=summary,
               verdict=Verdict.of_summary(summary), dir=os.fspath(out) if out else None,
               mode="inprocess", scenario=sc.name, sensitivity=sens)


def _regular(path):
    """Refuses what is not a regular file (a FIFO would block the reader) before it is opened."""
    try:
        st = os.stat(path)
    except OSError as e:
        raise RunDirError(f"{path}: cannot read ({e.strerror})") from None
    if not stat.S_ISREG(st.st_mode):
        raise RunDirError(f"{path}: not a regular file")


def _record(data, columns, path):
    try:
        return Record(data, columns)
    except ValueError as e:
        raise RunDirError(f"{path}: {e}") from None


def _read_csv_rows(path):
    _regular(path)
    try:
        with open(path, newline="") as f:
            header = f.readline().strip().split(",")
            data = np.loadtxt(f, delimiter=",", ndmin=2)
    except OSError as e:
        raise RunDirError(f"{path}: cannot read ({e.strerror})") from None
    except ValueError as e:
        raise RunDirError(f"{path}: not a record ({e})") from None
    if data.size == 0:
        data = np.zeros((0, len(header)))
    return header, data


def _read_events_csv(path):
    if not os.path.exists(path):
        return []
    _regular(path)
    try:
        with open(path, newline="") as f:
            return [Event(int(r["step"]), float(r["t"]), r["kind"], float(r["value"]),
                          int(r["joint"])) for r in csv.DictReader(f)]
    except (OSError, KeyError, ValueError) as e:
        raise RunDirError(f"{path}: not armloop's events.csv ({e})") from None


def read_run(dir, source="auto"):
    """Reads a run directory (any mode, an interrupted one too) into a Run.

    source "pb": record.pb (what the run streamed; an interrupted run's up to its last whole
    entry); "csv": record.csv and events.csv; "auto": record.pb when there is one. summary.json
    gives the summary and verdict; without it (a killed supervisor's directory) the verdict is
    "interrupted" and the summary None."""
    dir = os.fspath(dir)
    if not os.path.isdir(dir):
        raise RunDirError(f"{dir}: not a run directory (no such directory)")
    if source not in ("auto", "pb", "csv"):
        raise ValueError(f"source: auto, pb or csv, not {source!r}")
    pb = os.path.join(dir, "record.pb")
    summary = None
    spath = os.path.join(dir, "summary.json")
    if os.path.exists(spath):
        _regular(spath)
        try:
            with open(spath) as f:
                summary = json.load(f)
        except (OSError, ValueError) as e:
            raise RunDirError(f"{spath}: not a summary ({e})") from None
    use_pb = source == "pb" or (source == "auto" and os.path.exists(pb))
    info = {}
    if use_pb:
        _regular(pb)
        r = _core.read_record(pb)
        n = r["joint_count"]
        record = Record.of_rows(r["rows"], n)
        events = _events(r["events"])
        info = r
    else:
        csv_path = os.path.join(dir, "record.csv")
        header, data = _read_csv_rows(csv_path)
        n = (len(header) - 2) // 14
        cols = _columns(n)[0]
        if header != [c["name"] for c in cols]:
            raise RunDirError(f"{csv_path}: its header is not armloop's record.csv header")
        record = _record(data, cols, csv_path)
        events = _read_events_csv(os.path.join(dir, "events.csv"))
    sens = None
    sens_path = os.path.join(dir, "sensitivity.csv")
    if os.path.exists(sens_path):
        _, sdata = _read_csv_rows(sens_path)
        sens = _record(sdata, _columns(n, True)[1], sens_path)
    if summary is not None:
        try:
            verdict = Verdict.of_summary(summary)
        except (KeyError, TypeError, ValueError) as e:
            raise RunDirError(f"{spath}: not armloop's summary (verdict: {e!r})") from None
        complete = None
    else:
        verdict = Verdict("interrupted", _core.verdict_exit_code("interrupted"),
                          [f"{dir}: no summary.json: the run's supervisor was killed, or it is "
                           f"running (`armloop recover {dir}` writes the summary)"], [])
        complete = False
    return Run(record=record, events=events, summary=summary, verdict=verdict, dir=dir,
               mode=info.get("mode"), scenario=info.get("scenario"), sensitivity=sens,
               complete=complete,
               samples_lost=info.get("samples_lost") if summary is None else None)
