"""Distributed runs from Python through the launcher: the in-process record, read back whole or
interrupted, and Ctrl-C stopping every process of the run."""

import filecmp
import os
import selectors
import shutil
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

import armloop


@pytest.fixture(scope="module")
def lockstep(tmp_path_factory, domain, scenarios):
    root = tmp_path_factory.mktemp("lockstep")
    sc = armloop.Scenario.load(scenarios / "payload.textproto")
    steps = []
    run = armloop.run(sc, root / "run", mode="lockstep", domain=domain,
                      progress=lambda k, n: steps.append((k, n)))
    ref = armloop.run(sc, root / "ref")
    return run, ref, steps, root


def test_a_lockstep_run_is_the_in_process_one(lockstep):
    run, ref, steps, root = lockstep
    assert run.mode == "lockstep" and run.verdict.status == "ok" and run.complete
    assert run.samples_lost == 0
    for f in ["record.csv", "events.csv"]:
        assert filecmp.cmp(root / "run" / f, root / "ref" / f, shallow=False), f
    np.testing.assert_array_equal(run.record.data, ref.record.data)
    assert run.events == ref.events
    # progress came from the supervisor, in order, up to the last step
    assert steps and steps[-1] == (2400, 2400)
    assert [k for k, _ in steps] == sorted(k for k, _ in steps)


def test_a_streamed_record_cut_short_reads_and_recovers(lockstep, cli, tmp_path):
    run, ref, _, root = lockstep
    cut = tmp_path / "cut"
    cut.mkdir()
    data = (root / "run" / "record.pb").read_bytes()
    (cut / "record.pb").write_bytes(data[: len(data) // 2])  # what a kill -9 leaves
    part = armloop.read_run(cut)
    assert part.verdict.status == "interrupted" and part.summary is None
    n = len(part.record)
    assert 0 < n < 2400
    np.testing.assert_array_equal(part.record.data, ref.record.data[:n])
    p = cli("recover", cut)
    assert p.returncode == 1, p.stderr
    recovered = armloop.read_run(cut)
    assert recovered.verdict.status == "interrupted"
    assert recovered.summary["steps_recorded"] == n
    np.testing.assert_array_equal(recovered.record.data, part.record.data)
    np.testing.assert_array_equal(armloop.read_run(cut, source="csv").record.data,
                                  part.record.data)


def test_a_scenario_the_launcher_refuses_raises(tmp_path, domain, scenarios):
    sc = armloop.Scenario.load(scenarios / "nominal.textproto")
    with pytest.raises(ValueError):
        armloop.run(sc, tmp_path / "run", mode="sideways")
    blocker = tmp_path / "file"
    blocker.write_text("x")
    with pytest.raises(armloop.RunFailed) as e:
        armloop.run(sc, blocker / "run", mode="lockstep", domain=domain)
    assert e.value.exit_code == 2 and "--out" in str(e.value)


def test_a_freerun_run_with_a_transport_profile(tmp_path, domain, scenarios):
    sc = armloop.Scenario.load(scenarios / "nominal.textproto").set("duration_s", 1.0)
    run = armloop.run_distributed(sc, tmp_path / "run", mode="freerun", domain=domain,
                                  profile="udp", progress=False)
    assert run.mode == "freerun" and len(run.record) == 500
    assert run.summary["timing"]["processes"]  # the launcher's processes, each accounted
    assert run.verdict.status in ("ok", "degraded")  # a loaded machine may miss deadlines
    with pytest.raises(armloop.RunFailed) as e:
        armloop.run_distributed(sc, tmp_path / "other", mode="freerun", domain=domain,
                                profile="nope")
    assert e.value.exit_code == 2 and "--profile nope" in str(e.value)


_CHILD = r"""
import sys, armloop
sc = armloop.Scenario.load(sys.argv[1]).set("duration_s", 600.0)
def progress(k, n):
    print("step", k, flush=True)
try:
    armloop.run(sc, sys.argv[2], mode="lockstep", domain=int(sys.argv[3]), progress=progress)
except KeyboardInterrupt:
    print("interrupted", flush=True)
    sys.exit(130)
print("ended", flush=True)
"""


def _processes_with(marker):
    """PIDs of the processes whose environment holds marker (what this test started, only)."""
    pids = []
    for pid in os.listdir("/proc"):
        if not pid.isdigit():
            continue
        try:
            with open(f"/proc/{pid}/environ", "rb") as f:
                if marker.encode() in f.read():
                    pids.append(int(pid))
        except OSError:
            pass
    return pids


def test_ctrl_c_stops_every_process_of_the_run(tmp_path, domain, scenarios):
    marker = f"ARMLOOP_PY_CTRL_C_TEST={os.getpid()}"
    env = dict(os.environ, ARMLOOP_PY_CTRL_C_TEST=str(os.getpid()))
    child = subprocess.Popen(
        [sys.executable, "-c", _CHILD, str(scenarios / "nominal.textproto"), str(tmp_path / "run"),
         str(domain)], stdout=subprocess.PIPE, text=True, env=env, start_new_session=True)
    try:
        line = ""
        with selectors.DefaultSelector() as sel:  # the run is going: the supervisor reported
            sel.register(child.stdout, selectors.EVENT_READ)
            deadline = time.monotonic() + 60
            while not line.startswith("step") and time.monotonic() < deadline:
                if sel.select(timeout=max(0.0, deadline - time.monotonic())):
                    line = child.stdout.readline()
                    if not line:
                        break  # the child ended
        assert line.startswith("step"), "no progress within 60 s"
        running = [p for p in _processes_with(marker) if p != child.pid]
        assert len(running) >= 4  # launcher, supervisor, plant, two controllers
        child.send_signal(signal.SIGINT)  # to the Python process only, as Ctrl-C would
        out, _ = child.communicate(timeout=60)
    finally:
        if child.poll() is None:
            child.kill()
            child.wait()
    assert child.returncode == 130 and "interrupted" in out
    assert _processes_with(marker) == []
    run = armloop.read_run(tmp_path / "run")  # what was recorded survives
    assert run.verdict.status == "interrupted"
    assert 0 < len(run.record) < 300000


def test_a_changed_scenario_keeps_its_relative_paths(tmp_path, domain, scenarios):
    # generalization loads weights by a path relative to its file: the launcher gets the changed
    # text in a file of that folder (removed afterwards), so they resolve as in-process.
    folder = tmp_path / "scenarios"
    shutil.copytree(scenarios / "weights", folder / "weights")
    shutil.copy(scenarios / "generalization.textproto", folder)
    sc = armloop.Scenario.load(folder / "generalization.textproto").set("duration_s", 1.0)
    before = set(os.listdir(folder))
    run = armloop.run(sc, tmp_path / "run", mode="lockstep", domain=domain, progress=False)
    ref = armloop.run(sc, probe=False)
    assert run.verdict.status == "ok"
    np.testing.assert_array_equal(run.record.data, ref.record.data)
    assert set(os.listdir(folder)) == before
    # A folder that cannot be written: the file goes to the temporary folder, with a warning,
    # and the weights, relative to the original, are not found there (the launcher says so).
    os.chmod(folder, 0o555)
    try:
        if os.access(folder, os.W_OK):  # root ignores the mode: a folder that is not there
            os.chmod(folder, 0o755)
            sc = armloop.Scenario.load(folder / "generalization.textproto").set("duration_s", 1.0)
            shutil.rmtree(folder)
        with pytest.warns(RuntimeWarning, match="relative paths"):
            with pytest.raises(armloop.RunFailed) as e:
                armloop.run(sc, tmp_path / "other", mode="lockstep", domain=domain,
                            progress=False)
        assert "nominal-paper-joint1.textproto" in str(e.value)
    finally:
        if folder.exists():
            os.chmod(folder, 0o755)


def test_a_run_that_makes_no_record_is_not_the_previous_one(tmp_path, domain, scenarios,
                                                            monkeypatch):
    sc = armloop.Scenario.load(scenarios / "nominal.textproto").set("duration_s", 1.0)
    out = tmp_path / "run"
    armloop.run(sc, out, mode="lockstep", domain=domain, progress=False)
    monkeypatch.setenv("ARMLOOP_BIN", "/bin/false")  # a launcher that writes nothing, exit 1
    with pytest.raises(armloop.RunFailed) as e:
        armloop.run(sc, out, mode="lockstep", domain=domain, progress=False)
    assert e.value.exit_code == 1


def test_a_raising_progress_callback_stops_the_run(tmp_path, domain, scenarios, monkeypatch):
    marker = f"ARMLOOP_PY_CALLBACK_TEST={os.getpid()}"
    monkeypatch.setenv("ARMLOOP_PY_CALLBACK_TEST", str(os.getpid()))
    sc = armloop.Scenario.load(scenarios / "nominal.textproto").set("duration_s", 600.0)

    class Enough(Exception):
        pass

    def progress(step, steps):
        raise Enough(step)

    with pytest.raises(Enough):
        armloop.run(sc, tmp_path / "run", mode="lockstep", domain=domain, progress=progress)
    assert _processes_with(marker) == []
    assert armloop.read_run(tmp_path / "run").verdict.status == "interrupted"


def test_timeout_stops_the_run(tmp_path, domain, scenarios, monkeypatch):
    marker = f"ARMLOOP_PY_TIMEOUT_TEST={os.getpid()}"
    monkeypatch.setenv("ARMLOOP_PY_TIMEOUT_TEST", str(os.getpid()))
    sc = armloop.Scenario.load(scenarios / "nominal.textproto").set("duration_s", 600.0)
    with pytest.raises(TimeoutError):
        armloop.run(sc, tmp_path / "run", mode="lockstep", domain=domain, progress=False,
                    timeout_s=4)
    assert _processes_with(marker) == []
    assert armloop.read_run(tmp_path / "run").verdict.status == "interrupted"
