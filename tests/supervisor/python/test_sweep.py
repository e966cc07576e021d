"""Sweeps from a grid given in Python: every point's metrics are those of its own run, whatever
the number of workers; a bad point is refused before anything runs."""

import math

import pytest

import armloop


def test_the_grid_is_the_product_and_each_row_its_own_run(scenarios):
    base = armloop.Scenario.load(scenarios / "payload.textproto")
    grid = {"events[0].payload.mass_kg": [4.0, 16.0],
            "controller[0].neuro_pid.variant": ["paper", "normalized"]}
    calls = []
    table = armloop.sweep(base, grid, workers=2, progress=lambda d, n: calls.append((d, n)))
    assert len(table) == 4
    assert [(r["events[0].payload.mass_kg"], r["controller[0].neuro_pid.variant"])
            for r in table] == [(4.0, "paper"), (4.0, "normalized"), (16.0, "paper"),
                                (16.0, "normalized")]
    assert calls[-1] == (4, 4)
    for row in table:
        one = armloop.run(base.copy().update({k: row[k] for k in grid}), probe=False)
        for j in (1, 2):
            assert row[f"rms_error_{j}"] == one.summary["joints"][j - 1]["rms_error"]
            assert row[f"max_abs_torque_{j}"] == one.summary["joints"][j - 1]["max_abs_torque"]
        assert row["verdict"] == one.verdict.status
        assert row["summary"]["joints"] == one.summary["joints"]
    # a heavier payload costs the paper's variant more tracking error on joint 2
    assert table[2]["rms_error_2"] > table[0]["rms_error_2"]
    assert base.get("events[0].payload.mass_kg") == 8  # the base is unchanged


def test_workers_do_not_change_the_table(scenarios):
    grid = [{"events[0].payload.mass_kg": m} for m in (2.0, 6.0, 10.0)]
    one = armloop.sweep(scenarios / "payload.textproto", grid, workers=1, progress=False)
    two = armloop.sweep(scenarios / "payload.textproto", grid, workers=2, progress=False)
    assert [r["summary"]["joints"] for r in one] == [r["summary"]["joints"] for r in two]
    assert list(one.column("events[0].payload.mass_kg")) == [2.0, 6.0, 10.0]
    assert "rms_error_1" in str(one)
    import pandas as pd  # scripts/setup installs python3-pandas for the tests

    df = one.to_pandas()
    assert isinstance(df, pd.DataFrame) and len(df) == 3
    assert not math.isnan(df["rms_error_2"].iloc[0])


def test_a_bad_point_is_refused_before_any_run(scenarios):
    ran = []
    with pytest.raises(armloop.ScenarioError) as e:
        armloop.sweep(scenarios / "payload.textproto",
                      {"events[0].payload.mass_kg": [4.0, -1.0]},
                      progress=lambda d, n: ran.append(d))
    assert e.value.field is not None and "mass_kg" in e.value.field
    assert "grid point 1" in str(e.value)
    assert ran == []


def test_list_grids_may_change_other_fields_per_point(scenarios):
    table = armloop.sweep(scenarios / "payload.textproto",
                          [{"events[0].payload.mass_kg": 4.0}, {"seed": 3}], progress=False)
    assert table.columns()[:2] == ["events[0].payload.mass_kg", "seed"]
    assert "seed" in str(table).splitlines()[0]
    assert list(table.column("seed")) == [None, 3]


def test_ctrl_c_starts_no_more_points(scenarios):
    import os
    import signal

    seen, sent = [], []

    def progress(done, total):
        seen.append(done)
        if done >= 1 and not sent:  # as Ctrl-C, once, when the first point is done
            sent.append(done)
            os.kill(os.getpid(), signal.SIGINT)

    grid = {"events[0].payload.mass_kg": [float(m) for m in range(20)],
            "controller[0].neuro_pid.variant": ["paper", "normalized"]}  # 40 points
    base = armloop.Scenario.load(scenarios / "payload.textproto").set("duration_s", 60.0)
    with pytest.raises(KeyboardInterrupt):  # 40 runs of 30 000 steps: seconds on two cores
        armloop.sweep(base, grid, workers=2, progress=progress)
    assert seen and max(seen) < 40


def test_a_grid_value_must_be_a_list(scenarios):
    with pytest.raises(TypeError, match="list of values"):
        armloop.sweep(scenarios / "payload.textproto", {"seed": 3})
    import numpy as np

    table = armloop.sweep(scenarios / "payload.textproto",
                          {"events[0].payload.mass_kg": np.arange(0, 8, 4)}, progress=False)
    assert list(table.column("events[0].payload.mass_kg")) == [0, 4]
