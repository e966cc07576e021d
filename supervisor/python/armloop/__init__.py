"""armloop's Python API (docs/python.md): scenarios in, runs as numpy arrays out.

    import armloop
    sc = armloop.Scenario.load("supervisor/scenarios/payload.textproto")
    run = armloop.run(sc)                      # in-process, the CLI's loop and metrics
    run.record["q1"], run.record.units["q1"]   # numpy arrays per column, with units
    run.verdict.status, run.summary["joints"][0]["rms_error"]
    armloop.read_run("runs/payload")           # any run directory, record.pb or CSV
    armloop.run(sc, mode="lockstep", domain=7) # distributed, through the launcher
    armloop.sweep(sc, {"events[0].payload.mass_kg": [4, 8, 16]})
"""

from .errors import RunDirError, RunFailed, ScenarioError
from .record import Event, Record, Verdict
from .scenario import Scenario
from .run import Run, read_run, run
from .distributed import launcher_path, run_distributed
from .sweep import SweepTable, sweep

__all__ = [
    "Event", "Record", "Run", "RunDirError", "RunFailed", "Scenario", "ScenarioError",
    "SweepTable", "Verdict", "launcher_path", "read_run", "run", "run_distributed", "sweep",
]
