"""Scenarios from a file, text or a dict; changes by field path; errors with file:line and field."""

import os

import pytest

import armloop


def test_load_reads_what_the_cli_resolves(scenarios):
    sc = armloop.Scenario.load(scenarios / "payload.textproto")
    assert sc.name == "payload"
    assert sc.joint_count == 2
    assert sc.dt == 0.002
    assert sc.steps == 2400  # 4.8 s
    assert sc.controllers == ["neuro_pid/paper", "neuro_pid/paper"]
    assert sc.text == (scenarios / "payload.textproto").read_text()


def test_text_and_dict_forms_round_trip(scenarios):
    sc = armloop.Scenario.load(scenarios / "payload.textproto")
    d = sc.to_dict()
    assert d["duration_s"] == 4.8
    assert d["events"][0]["payload"]["mass_kg"] == 8
    again = armloop.Scenario.from_dict(d)
    assert again.to_dict() == d
    assert armloop.Scenario.from_text(again.text).to_dict() == d


def test_set_changes_a_field_and_revalidates(scenarios):
    sc = armloop.Scenario.load(scenarios / "payload.textproto")
    sc.set("events[0].payload.mass_kg", 4.0).set("controller[0].neuro_pid.variant", "normalized")
    assert sc.get("events[0].payload.mass_kg") == 4.0
    assert sc.controllers == ["neuro_pid/normalized"] * 2
    assert sc.path.endswith("payload.textproto (modified)")
    assert "mass_kg: 4" in sc.text
    assert "ω = 20 rad/s" in sc.text  # the description's text as written, not escaped


def test_a_bad_value_in_a_file_names_its_line_and_field(tmp_path):
    f = tmp_path / "bad.textproto"
    f.write_text('name: "bad"\nduration_s: 2\nreference { paper_eq23 {} }\nseed: 1\n'
                 'events { t_s: 5 payload { mass_kg: 1 } }\n')
    with pytest.raises(armloop.ScenarioError) as e:
        armloop.Scenario.load(f)
    assert e.value.file == str(f)
    assert e.value.line == 5
    assert e.value.field == "events[0].t_s"
    assert "duration_s" in e.value.reason
    assert str(e.value).startswith(f"{f}:5: events[0].t_s: ")


def test_a_syntax_error_names_line_and_column(tmp_path):
    f = tmp_path / "syntax.textproto"
    f.write_text('name: "x"\nduration_s: 2\nreference { paper_eq23 {\n')
    with pytest.raises(armloop.ScenarioError) as e:
        armloop.Scenario.load(f)
    assert e.value.file == str(f)
    assert e.value.line is not None and e.value.column is not None


def test_a_file_that_is_not_there_or_not_a_file_is_refused(tmp_path):
    with pytest.raises(armloop.ScenarioError) as e:
        armloop.Scenario.load(tmp_path / "none.textproto")
    assert "none.textproto" in str(e.value)
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    with pytest.raises(armloop.ScenarioError) as e:  # refused without blocking on the FIFO
        armloop.Scenario.load(fifo)
    assert "fifo" in str(e.value)


def test_a_dict_with_an_unknown_field_or_wrong_type_names_it():
    with pytest.raises(armloop.ScenarioError) as e:
        armloop.Scenario.from_dict({"name": "x", "durationz": 3})
    assert e.value.file == "<dict>" and e.value.field == "durationz"
    with pytest.raises(armloop.ScenarioError) as e:
        armloop.Scenario.from_dict({"name": "x", "duration_s": "long"})
    assert e.value.field == "duration_s" and "long" in e.value.reason
    with pytest.raises(armloop.ScenarioError) as e:
        armloop.Scenario.from_dict({"name": "x", "events": [{"payload": {"mass": 1}}]})
    assert e.value.field == "events[0].payload.mass"
    with pytest.raises(armloop.ScenarioError):
        armloop.Scenario.from_dict({"name": object()})


def test_a_refused_change_leaves_the_scenario_as_it_was(scenarios):
    sc = armloop.Scenario.load(scenarios / "payload.textproto")
    before = sc.text
    with pytest.raises(armloop.ScenarioError) as e:
        sc.set("duration_s", -1)
    assert e.value.field == "duration_s"
    assert "(modified)" in e.value.file and e.value.line is not None
    assert sc.text == before
    with pytest.raises(armloop.ScenarioError):
        sc.set("events[7].t_s", 1.0)  # index out of range
    with pytest.raises(armloop.ScenarioError):
        sc.set("no such.path", 1)
    assert sc.text == before


def _refused_by_both(cli, f, out):
    """The CLI refuses the file (exit 2, nothing run) and so does Scenario.load: (CLI's stderr,
    pytest's ExceptionInfo of the ScenarioError)."""
    p = cli("run", "--mode", "inprocess", f, "--out", out, "--no-figures", check=False)
    assert p.returncode == 2, p.stderr
    with pytest.raises(armloop.ScenarioError) as e:
        armloop.Scenario.load(f)
    return p.stderr, e


def test_unstable_gains_are_refused_at_load_as_the_cli_refuses_them(scenarios, cli, tmp_path):
    # issue 19's load-time gain check: the 6-link direct-drive arm at ω = 10 is refused, by the
    # CLI (exit 2, nothing run) and by Python with the same message.
    text = (scenarios / "arm6-payload-fixed_pid.textproto").read_text()
    text = text.replace('on_unstable: "off"', 'on_unstable: "refuse"')
    text = text.replace("omega_rad_s: 5", "omega_rad_s: 10")
    f = tmp_path / "arm6-w10.textproto"
    f.write_text(text)
    stderr, e = _refused_by_both(cli, f, tmp_path / "run")
    assert str(e.value) in stderr
    assert e.value.file == str(f) and e.value.line is not None
    assert not (tmp_path / "run").exists()


def test_numpy_values_are_scenario_values(scenarios):
    import numpy as np

    sc = armloop.Scenario.load(scenarios / "payload.textproto")
    sc.update({"seed": np.int64(3), "events[0].payload.mass_kg": np.float32(4.5)})
    assert sc.seed == 3 and sc.get("events[0].payload.mass_kg") == 4.5


def test_a_file_that_is_not_utf8_is_refused_naming_the_byte(tmp_path, scenarios):
    f = tmp_path / "latin1.textproto"
    f.write_bytes(b"# caf\xe9\n" + (scenarios / "nominal.textproto").read_bytes())
    with pytest.raises(armloop.ScenarioError) as e:
        armloop.Scenario.load(f)
    assert e.value.file == str(f) and "not UTF-8" in e.value.reason and "byte 5" in e.value.reason


def test_weights_that_cannot_be_read_refuse_the_scenario_as_the_cli_does(tmp_path, scenarios,
                                                                         cli):
    # generalization.textproto loads the weights nominal learned, by a path relative to the file
    text = (scenarios / "generalization.textproto").read_text()
    (tmp_path / "weights").mkdir()
    for j in (1, 2):
        (tmp_path / "weights" / f"nominal-paper-joint{j}.textproto").write_text("garbage {\n")
    f = tmp_path / "generalization.textproto"
    f.write_text(text)
    stderr, e = _refused_by_both(cli, f, tmp_path / "run")
    assert "nominal-paper-joint1.textproto" in str(e.value)
    assert "nominal-paper-joint1.textproto" in stderr
    # the shipped file, its weights beside it, loads; changed, its paths still resolve there
    sc = armloop.Scenario.load(scenarios / "generalization.textproto").set("duration_s", 1.0)
    assert sc.path.endswith("generalization.textproto (modified)")
    assert len(armloop.run(sc, probe=False).record) == 500
