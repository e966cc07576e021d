"""In-process runs from Python: the CLI's record byte for byte, arrays equal to the CSV, the
verdict and summary of the CLI's run, Ctrl-C abandoning a run."""

import csv
import filecmp
import json
import math
import os
import signal
import threading

import numpy as np
import pytest

import armloop

RECORD_FILES = ["record.csv", "record.pb", "events.csv", "sensitivity.csv", "columns.json"]


def _summary_without_timing(path):
    s = json.loads(path.read_text())
    s.pop("timing")
    return s


@pytest.mark.parametrize("name", ["payload", "payload-normalized", "arm3-payload-fixed_pid"])
def test_a_python_run_writes_the_clis_record_byte_for_byte(scenarios, cli, tmp_path, name):
    f = scenarios / f"{name}.textproto"
    p = cli("run", "--mode", "inprocess", f, "--out", tmp_path / "cli", "--no-figures")
    run = armloop.run(armloop.Scenario.load(f), tmp_path / "py")
    written = sorted(p.name for p in (tmp_path / "cli").iterdir())
    assert sorted(p.name for p in (tmp_path / "py").iterdir()) == written
    assert set(RECORD_FILES) <= set(written)
    for file in written:  # the record, its columns, the learned weights (neuro controllers)
        if file == "summary.json":
            continue
        assert filecmp.cmp(tmp_path / "cli" / file, tmp_path / "py" / file, shallow=False), file
    assert _summary_without_timing(tmp_path / "py" / "summary.json") == \
        _summary_without_timing(tmp_path / "cli" / "summary.json")
    assert run.exit_code == p.returncode
    assert run.summary == json.loads((tmp_path / "py" / "summary.json").read_text())


def test_the_arrays_are_record_csv_parsed_by_pythons_csv_module(scenarios, tmp_path):
    run = armloop.run(scenarios / "payload.textproto", tmp_path / "py")
    with open(tmp_path / "py" / "record.csv", newline="") as f:
        rows = list(csv.reader(f))
    header, values = rows[0], rows[1:]
    assert run.record.columns == header
    assert len(run.record) == len(values) == 2400
    for c, name in enumerate(header):
        expected = np.array([float(r[c]) for r in values])
        np.testing.assert_array_equal(run.record[name], expected, err_msg=name)
    columns = json.loads((tmp_path / "py" / "columns.json").read_text())["files"][0]["columns"]
    assert {c["name"]: c["unit"] for c in columns} == run.record.units
    assert run.record.units["u1"] == "N·m" and run.record.units["q2"] == "rad"
    j2 = run.record.joint(2)
    np.testing.assert_array_equal(j2["q"], run.record["q2"])
    np.testing.assert_array_equal(j2["k1"], run.record["k1_2"])
    np.testing.assert_array_equal(run.record.error(1), run.record["q1"] - run.record["qd1"])
    # The summary's RMS is the record's (ε = q − q_d over every step).
    rms = math.sqrt(np.mean(run.record.error(1) ** 2))
    assert run.summary["joints"][0]["rms_error"] == pytest.approx(rms, rel=1e-12)


def test_events_and_verdict(scenarios):
    run = armloop.run(scenarios / "payload.textproto")
    assert run.dir is None
    assert [(e.step, e.kind, e.value) for e in run.events] == [(1000, "payload", 8.0),
                                                              (2100, "payload", 0.0)]
    assert run.verdict.status == "ok" and run.verdict.ok and run.exit_code == 0
    assert run.summary["record_sha256"] == ""  # nothing written
    assert run.sensitivity is not None and run.sensitivity.columns == ["t", "sens_true1",
                                                                        "sens_true2"]
    assert armloop.run(scenarios / "payload.textproto", probe=False).sensitivity is None


def test_a_diverging_run_says_so(tmp_path, cli, scenarios):
    # The 6-link direct-drive arm's normalized variant diverges at step 1256 (docs/method.md).
    f = scenarios / "arm6-payload-normalized.textproto"
    p = cli("run", "--mode", "inprocess", f, "--out", tmp_path / "cli", "--no-figures")
    run = armloop.run(f)
    assert p.returncode == 3
    assert run.verdict.status == "diverged" and run.exit_code == 3
    assert run.summary["verdict"]["divergence"]["joint"] >= 1
    assert len(run.record) < run.summary["steps_expected"]


def test_seed_replaces_the_scenarios_as_the_cli_flag_does(scenarios, cli, tmp_path):
    f = scenarios / "noisy.textproto"
    cli("run", "--mode", "inprocess", f, "--seed", 7, "--out", tmp_path / "cli", "--no-figures")
    armloop.run(f, tmp_path / "py", seed=7)
    assert filecmp.cmp(tmp_path / "cli" / "record.csv", tmp_path / "py" / "record.csv",
                       shallow=False)
    other = armloop.run(f, seed=8)
    assert not np.array_equal(other.record["qmeas1"],
                              armloop.read_run(tmp_path / "py").record["qmeas1"])


def test_an_exception_from_progress_abandons_the_run_and_writes_nothing(scenarios, tmp_path):
    seen = []

    def progress(step, steps):
        seen.append(step)
        if step >= steps // 2:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        armloop.run(scenarios / "payload.textproto", tmp_path / "py", progress=progress)
    assert 0 < max(seen) < 2400
    assert not (tmp_path / "py").exists()  # the run directory's check leaves nothing behind


def test_ctrl_c_abandons_an_in_process_run_and_writes_nothing(tmp_path):
    # A real SIGINT while the loop runs in C++ without the GIL, sent by another thread: Python
    # sees it at the next tenth of the steps, and the run is abandoned there.
    from conftest import SOURCE

    long = SOURCE / "tests" / "supervisor" / "data" / "long-40s.textproto"
    sc = armloop.Scenario.load(long).set("duration_s", 600.0)  # 300 000 steps
    seen = []
    timer = threading.Timer(0.05, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            armloop.run(sc, tmp_path / "py", probe=False, progress=lambda k, n: seen.append(k))
    finally:
        timer.cancel()
    assert max(seen, default=0) < 300000
    assert not (tmp_path / "py").exists()


def test_figures_need_a_run_directory(scenarios):
    with pytest.raises(ValueError, match="figures"):
        armloop.run(scenarios / "payload.textproto", figures=True)


def test_an_unwritable_run_directory_is_refused_before_the_run(scenarios, tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("not a directory")
    with pytest.raises(armloop.RunDirError) as e:
        armloop.run(scenarios / "payload.textproto", blocker / "run")
    assert str(blocker) in str(e.value)


def test_pandas(scenarios):
    import pandas as pd  # scripts/setup installs python3-pandas for the tests
    run = armloop.run(scenarios / "payload.textproto", probe=False)
    df = run.to_pandas()
    assert isinstance(df, pd.DataFrame)
    assert list(df.columns) == run.record.columns and len(df) == 2400
    np.testing.assert_array_equal(df["u2"].to_numpy(), run.record["u2"])
    assert df.attrs["units"]["t"] == "s"
