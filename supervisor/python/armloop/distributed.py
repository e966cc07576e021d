"""Distributed runs (lockstep or free-run) through armloop's launcher: the plant, one controller
per joint and the supervisor as separate processes over DDS, on this machine."""

import os
import re
import signal
import subprocess
import sys
import tempfile
import threading
import time
import warnings

from . import _locations
from .errors import RunFailed
from .run import _as_scenario, _progress_bar, read_run

__all__ = ["run_distributed", "launcher_path"]

_STEP_LINE = re.compile(r"supervisor: step (\d+)/(\d+)")
_INFO_LINE = re.compile(r"\[(info|debug|trace)\]")


def launcher_path():
    """The `armloop` launcher: $ARMLOOP_BIN, else the one built or installed with this package."""
    return os.environ.get("ARMLOOP_BIN") or _locations.ARMLOOP


def _scenario_file(sc):
    """(path, temporary): the scenario's own file when its bytes are the text, else the text in a
    new hidden file of the folder its relative paths are taken from (the original file's; the
    working directory for "<text>" and "<dict>"). When that folder cannot be written, the file
    goes to the temporary folder, with a warning: relative paths in it then do not resolve."""
    if os.path.isfile(sc.path):
        with open(sc.path, "rb") as f:
            if f.read() == sc.text.encode("utf-8"):
                return sc.path, False
    original = sc.path[: -len(" (modified)")] if sc.path.endswith(" (modified)") else sc.path
    folder = (os.path.dirname(original) or ".") if not original.startswith("<") else "."
    prefix = ".armloop-" + re.sub(r"[^\w.-]", "_", sc.name)[:40] + "-"
    try:
        fd, path = tempfile.mkstemp(prefix=prefix, suffix=".textproto", dir=folder)
    except OSError as e:
        warnings.warn(f"cannot write the changed scenario into {folder} ({e.strerror}): it goes "
                      "to the temporary folder, where its relative paths (load_weights) do not "
                      "resolve", RuntimeWarning, stacklevel=3)
        fd, path = tempfile.mkstemp(prefix=prefix, suffix=".textproto")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(sc.text)
    except BaseException:
        os.unlink(path)
        raise
    return path, True


def _stamp(path):
    try:
        st = os.stat(path)
        return (st.st_ino, st.st_mtime_ns, st.st_size)
    except OSError:
        return None


def run_distributed(scenario, out=None, *, mode="lockstep", domain=0, profile="default",
                    seed=None, figures=False, progress=None, log_level="warn", timeout_s=None,
                    print_summary=False):
    """Runs a scenario as `armloop run --mode MODE` does and returns its Run (read_run of its
    directory). ``out`` defaults to runs/<name>. ``progress``: True for a bar on stderr, a
    callable(step, steps), False for none, None (a bar when stderr is a terminal); it is called
    from a thread that reads the processes' output, and an exception it raises stops the run (and
    is raised here). The processes' warnings and errors go to stderr; ``print_summary`` passes
    the launcher's summary to stdout.

    Ctrl-C (KeyboardInterrupt) is passed to the launcher, which stops every process of the run by
    PID; it is re-raised once they are gone (after 30 s, or at a second Ctrl-C, the launcher and
    its processes are killed by PID).
    ``timeout_s`` does the same to a run that takes longer, raising TimeoutError. A run that ran
    but went wrong is returned with its verdict; a run the launcher refused or could not make
    (exit 2: a bad flag or scenario; or no record written) raises RunFailed with its message."""
    if mode not in ("lockstep", "freerun"):
        raise ValueError(f"mode: lockstep or freerun, not {mode!r}")
    sc = _as_scenario(scenario)
    out = os.fspath(out) if out else os.path.join("runs", sc.name)
    if progress is None:
        progress = sys.stderr.isatty()
    callback = _progress_bar if progress is True else (progress or None)
    before = {f: _stamp(os.path.join(out, f)) for f in ("summary.json", "record.pb")}
    path, temporary = _scenario_file(sc)
    last = [None]
    if callback is not None:
        user = callback

        def callback(step, steps):  # noqa: F811 - the user's, with the last step kept
            last[0] = (step, steps)
            user(step, steps)
    try:
        cmd = [launcher_path(), "run", "--mode", mode, path, "--out", out,
               "--domain", str(domain), "--profile", profile,
               "--log-level", "info" if callback else log_level]
        if seed is not None:
            cmd += ["--seed", str(seed)]
        if not figures:
            cmd.append("--no-figures")
        code, messages, summary = _launch(cmd, callback, timeout_s, f"the {mode} run of {sc.name}")
    finally:
        if temporary:
            os.unlink(path)
        if progress is True and last[0] and last[0][0] < last[0][1]:
            sys.stderr.write("\n")  # the bar's line ended by a run that stopped short
    if print_summary:
        sys.stdout.write(summary)
    written = any(_stamp(os.path.join(out, f)) not in (None, before[f]) for f in before)
    if code == 2 or not written:
        raise RunFailed(f"armloop run made no run (exit {code}): "
                        f"{messages.strip() or summary.strip()}", code)
    return read_run(out)


def _launch(cmd, callback, timeout_s, what):
    """Runs the launcher (in this process group: Ctrl-C at a terminal, or a signal to the group,
    reaches it and its processes too); returns (exit code, its stderr's warnings and errors, its
    stdout)."""
    messages, summary, failure = [], [], []
    proc = None
    try:
        proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)

        def pump_stderr():  # always drained, so that no process blocks on a full pipe
            for line in proc.stderr:
                m = _STEP_LINE.search(line)
                if m and callback and not failure:
                    try:
                        callback(int(m.group(1)), int(m.group(2)))
                    except BaseException as e:  # noqa: B902 - raised again in the caller
                        failure.append(e)
                elif not (callback and _INFO_LINE.search(line)):
                    messages.append(line)
                    sys.stderr.write(line)

        pumps = [threading.Thread(target=pump_stderr, daemon=True),
                 threading.Thread(target=lambda: summary.extend(proc.stdout), daemon=True)]
        for p in pumps:
            p.start()
        deadline = None if timeout_s is None else time.monotonic() + timeout_s
        while True:
            try:
                proc.wait(timeout=0.1)
                break
            except subprocess.TimeoutExpired:
                if failure:
                    _stop(proc)
                    break
                if deadline is not None and time.monotonic() > deadline:
                    _stop(proc)
                    raise TimeoutError(f"{what} did not end within {timeout_s} s: "
                                       "stopped") from None
        for p in pumps:
            p.join(timeout=5)
    except BaseException:  # Ctrl-C anywhere in here: stop the run first
        if proc is not None:
            _stop(proc)
        raise
    if failure:
        raise failure[0]
    return proc.returncode, "".join(messages), "".join(summary)


def _descendants(pid):
    """The PIDs of pid's descendants, from /proc (children before their own children)."""
    parent = {}
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                with open(f"/proc/{entry}/stat") as f:
                    parent[int(entry)] = int(f.read().rsplit(")", 1)[1].split()[1])
            except (OSError, IndexError, ValueError):
                pass
    found, frontier = [], [pid]
    while frontier:
        children = [c for c, p in parent.items() if p in frontier]
        found += children
        frontier = children
    return found


def _stop(proc, grace_s=30):
    """SIGINT to the launcher (it stops its processes by PID and waits for them); after grace_s,
    or at a second Ctrl-C, SIGKILL to the launcher and each process it started, by PID."""
    if proc.poll() is None:
        proc.send_signal(signal.SIGINT)
    try:
        proc.wait(timeout=grace_s)
    except (subprocess.TimeoutExpired, KeyboardInterrupt) as e:
        for pid in _descendants(proc.pid) + [proc.pid]:
            try:
                os.kill(pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
        proc.wait()
        if isinstance(e, KeyboardInterrupt):
            raise
