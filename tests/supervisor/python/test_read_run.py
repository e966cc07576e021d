"""Reading run directories: record.pb and record.csv agree, an interrupted run's record up to its
last whole entry, hostile files refused with their names."""

import json
import shutil

import numpy as np
import pytest

import armloop


@pytest.fixture
def made(scenarios, cli, tmp_path):
    cli("run", "--mode", "inprocess", scenarios / "payload.textproto", "--out", tmp_path / "run",
        "--no-figures")
    return tmp_path / "run"


def test_pb_and_csv_read_the_same(made):
    pb = armloop.read_run(made, source="pb")
    cs = armloop.read_run(made, source="csv")
    assert pb.record.columns == cs.record.columns
    np.testing.assert_array_equal(pb.record.data, cs.record.data)
    assert pb.events == cs.events
    assert pb.summary == cs.summary == json.loads((made / "summary.json").read_text())
    assert pb.verdict.status == "ok" and pb.mode == "inprocess" and pb.scenario == "payload"
    assert pb.sensitivity is not None and len(pb.sensitivity) == len(pb.record)


def test_an_interrupted_run_reads_up_to_its_last_whole_entry(made, cli, tmp_path):
    whole = armloop.read_run(made)
    cut = tmp_path / "cut"
    cut.mkdir()
    data = (made / "record.pb").read_bytes()
    (cut / "record.pb").write_bytes(data[: len(data) * 3 // 5])  # a kill mid-entry
    run = armloop.read_run(cut)
    assert run.summary is None
    assert run.verdict.status == "interrupted" and run.exit_code == 1
    assert "armloop recover" in run.verdict.problems[0]
    assert not run.complete
    n = len(run.record)
    assert 0 < n < len(whole.record)
    np.testing.assert_array_equal(run.record.data, whole.record.data[:n])
    # (`armloop recover` of such a directory: test_distributed.py, on a streamed record.)


def test_hostile_directories_are_refused_naming_the_file(made, tmp_path):
    with pytest.raises(armloop.RunDirError, match="no such directory"):
        armloop.read_run(tmp_path / "none")
    garbage = tmp_path / "garbage"
    garbage.mkdir()
    (garbage / "record.pb").write_bytes(b"\xff" * 64)
    with pytest.raises(armloop.RunDirError) as e:
        armloop.read_run(garbage)
    assert "record.pb" in str(e.value)
    csv_only = tmp_path / "csv"
    shutil.copytree(made, csv_only)
    (csv_only / "record.pb").unlink()
    text = (csv_only / "record.csv").read_text().replace("qdot1", "qdotX", 1)
    (csv_only / "record.csv").write_text(text)
    with pytest.raises(armloop.RunDirError, match="header"):
        armloop.read_run(csv_only)
    (csv_only / "record.csv").write_text("t,q1\n0,nope\n")
    with pytest.raises(armloop.RunDirError, match="record.csv"):
        armloop.read_run(csv_only)
    (csv_only / "summary.json").write_text("{ not json")
    with pytest.raises(armloop.RunDirError, match="summary.json"):
        armloop.read_run(csv_only)
    with pytest.raises(ValueError):
        armloop.read_run(made, source="mcap")
