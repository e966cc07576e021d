"""Distributed runs (lockstep or free-run) through armloop's launcher: the plant, one controller
per joint and the supervisor as separate processes over DDS, on this machine."""

import os
import re
import signal
import subprocess
import sys
import tempfile
import threading

from . import _locations
from .errors import RunFailed
from .run import _as_scenario, _progress_bar, read_run

__all__ = ["run_distributed", "launcher_path"]

_STEP_LINE = re.compile(r"supervisor: step (\d+)/(\d+)")
_INFO_LINE = re.compile(r"\[(info|debug|trace)\]")


def launcher_path():
    """The `armloop` launcher: $ARMLOOP_BIN, else the one built or installed with this package."""
    return os.environ.get("ARMLOOP_BIN") or _locations.ARMLOOP


def _scenario_file(sc, tmp):
    """The scenario's own file when its text is that file's, else its text written to tmp."""
    if os.path.isfile(sc.path):
        with open(sc.path) as f:
            if f.read() == sc.text:
                return sc.path
    path = os.path.join(tmp, re.sub(r"[^\w.-]", "_", sc.name) + ".textproto")
    with open(path, "w") as f:
        f.write(sc.text)
    return path


def run_distributed(scenario, out=None, *, mode="lockstep", domain=0, profile="default",
                    seed=None, figures=False, progress=None, log_level="warn", timeout_s=None):
    """Runs a scenario as `armloop run --mode MODE` does and returns its Run (read_run of its
    directory). ``out`` defaults to runs/<name>. ``progress``: True for a bar on stderr, a
    callable(step, steps), False for none, None (a bar when stderr is a terminal). The processes'
    warnings and errors go to stderr.

    Ctrl-C (KeyboardInterrupt) is passed to the launcher, which stops every process of the run by
    PID; it is re-raised once they are gone. A run that ran but went wrong is returned with its
    verdict; a scenario or flag the launcher refuses (exit 2, nothing started) raises RunFailed
    with its message."""
    if mode not in ("lockstep", "freerun"):
        raise ValueError(f"mode: lockstep or freerun, not {mode!r}")
    sc = _as_scenario(scenario)
    out = os.fspath(out) if out else os.path.join("runs", sc.name)
    if progress is None:
        progress = sys.stderr.isatty()
    callback = _progress_bar if progress is True else (progress or None)
    with tempfile.TemporaryDirectory(prefix="armloop-scenario-") as tmp:
        cmd = [launcher_path(), "run", "--mode", mode, _scenario_file(sc, tmp), "--out", out,
               "--domain", str(domain), "--profile", profile,
               "--log-level", "info" if callback else log_level]
        if seed is not None:
            cmd += ["--seed", str(seed)]
        if not figures:
            cmd.append("--no-figures")
        proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        messages = []

        def pump_stderr():  # the processes' warnings and errors passed on, progress to callback
            for line in proc.stderr:
                m = _STEP_LINE.search(line)
                if m and callback:
                    callback(int(m.group(1)), int(m.group(2)))
                elif not (callback and _INFO_LINE.search(line)):
                    messages.append(line)
                    sys.stderr.write(line)

        summary = []
        pumps = [threading.Thread(target=pump_stderr, daemon=True),
                 threading.Thread(target=lambda: summary.extend(proc.stdout), daemon=True)]
        for p in pumps:
            p.start()
        try:
            proc.wait(timeout=timeout_s)
        except KeyboardInterrupt:
            _stop(proc)
            raise
        except subprocess.TimeoutExpired:
            _stop(proc)
            raise TimeoutError(f"the {mode} run of {sc.name} did not end within {timeout_s} s: "
                               "stopped") from None
        for p in pumps:
            p.join(timeout=5)
    if proc.returncode == 2 or not os.path.isdir(out):
        raise RunFailed(f"armloop run refused the run (exit {proc.returncode}): "
                        f"{''.join(messages).strip() or ''.join(summary).strip()}",
                        proc.returncode)
    return read_run(out)


def _stop(proc, grace_s=30):
    """SIGINT to the launcher (it stops its processes by PID and waits for them), SIGKILL after
    grace_s."""
    if proc.poll() is None:
        proc.send_signal(signal.SIGINT)
    try:
        proc.wait(timeout=grace_s)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()
