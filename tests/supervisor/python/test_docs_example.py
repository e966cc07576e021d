"""docs/python.md's worked example, run as it stands: it draws its figure, the numbers it prints
are the runs' own (recomputed here from record.csv with the csv module), and the output pasted
into the doc is what it prints now."""

import csv
import json
import math
import os
import pathlib
import re

# The repository root: $ARMLOOP_SOURCE_DIR (ctest sets it), else three folders up from this one.
SOURCE = pathlib.Path(os.environ.get("ARMLOOP_SOURCE_DIR")
                      or pathlib.Path(__file__).resolve().parents[3])
DOC = SOURCE / "docs" / "python.md"
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def _section(text, heading):
    """The lines of the `## heading` section, up to the next `## ` heading."""
    lines = text.splitlines()
    start = lines.index(heading) + 1
    end = next((i for i in range(start, len(lines)) if lines[i].startswith("## ")), len(lines))
    return lines[start:end]


def _fenced_blocks(lines):
    """[(language, text)] of the section's fenced blocks, in order."""
    blocks, lang, body = [], None, []
    for line in lines:
        if lang is None:
            m = re.fullmatch(r"```(\w*)\s*", line)
            if m:
                lang, body = m.group(1), []
        elif line.strip() == "```":
            blocks.append((lang, "\n".join(body) + "\n"))
            lang = None
        else:
            body.append(line)
    assert lang is None, f"{DOC}: a fenced block in 'Worked example' is not closed"
    return blocks


def _example_and_output():
    blocks = _fenced_blocks(_section(DOC.read_text(encoding="utf-8"), "## Worked example"))
    python = [i for i, (lang, _) in enumerate(blocks) if lang == "python"]
    assert len(python) == 1, f"{DOC}: 'Worked example' should hold one python block"
    text = [body for lang, body in blocks[python[0] + 1:] if lang == "text"]
    assert text, f"{DOC}: no ```text block (the example's output) after the example"
    return blocks[python[0]][1], text[0]


def _normalized(output):
    return "\n".join(line.rstrip() for line in output.rstrip().splitlines())


def _record_columns(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    assert rows, f"{path}: no rows"
    return {name: [float(r[name]) for r in rows] for name in rows[0]}


def _png_size(path):
    data = path.read_bytes()
    assert data[:8] == PNG_SIGNATURE, f"{path}: not a PNG"
    assert data[12:16] == b"IHDR"
    return len(data), int.from_bytes(data[16:20], "big"), int.from_bytes(data[20:24], "big")


def test_the_worked_example_runs_and_prints_what_the_doc_shows(tmp_path, monkeypatch, capsys):
    code, pasted = _example_and_output()
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("ARMLOOP_SOURCE_DIR", str(SOURCE))
    namespace = {"__name__": "docs_python_worked_example"}
    try:
        exec(compile(code, f"{DOC} (Worked example)", "exec"), namespace)
    finally:
        if "plt" in namespace:
            namespace["plt"].close("all")
    printed = capsys.readouterr().out

    # The figure: a PNG of the two panels, not an empty canvas.
    png = tmp_path / "payload-errors.png"
    assert png.is_file()
    size, width, height = _png_size(png)
    assert size > 20_000, f"{png}: {size} bytes"
    assert width >= 600 and height >= 400, (width, height)

    # The numbers printed are those of the runs' records, recomputed here without armloop.
    runs = namespace["runs"]
    assert list(runs) == ["payload", "payload-normalized"]
    rows = {}
    for line in printed.splitlines():
        cells = line.split()
        if len(cells) == 7 and cells[0] in runs:
            rows[(cells[0], int(cells[2]))] = cells
    controllers = set()
    for name, run in runs.items():
        run_dir = tmp_path / run.dir  # the example's paths are relative to the working directory
        assert run_dir.is_dir(), run_dir
        summary = json.loads((run_dir / "summary.json").read_text())
        assert summary["scenario"] == name
        assert summary["verdict"]["status"] == "ok"
        steps = summary["steps_recorded"]
        assert f"{name}: verdict ok, {steps} steps, record in {run.dir}" in printed
        columns = _record_columns(run_dir / "record.csv")
        after = [t >= summary["transient_s"] for t in columns["t"]]
        for j, joint in enumerate(summary["joints"], start=1):
            error = [q - qd for q, qd in zip(columns[f"q{j}"], columns[f"qd{j}"])]
            rms = math.sqrt(sum(e * e for e in error) / len(error))
            max_after = max(abs(e) for e, a in zip(error, after) if a)
            u_max = max(abs(u) for u in columns[f"u{j}"])
            assert math.isclose(joint["rms_error"], rms, rel_tol=1e-12, abs_tol=1e-15)
            assert math.isclose(joint["max_abs_error_after_transient"], max_after, rel_tol=1e-12)

            cells = rows.get((name, j))
            assert cells, f"no printed row for {name} joint {j}:\n{printed}"
            assert cells[1] == joint["controller"]
            controllers.add(cells[1])
            assert cells[3] == f"{rms * 1e3:.3f}", (name, j, cells[3], rms)
            assert abs(float(cells[3]) - rms * 1e3) <= 5e-4
            assert cells[4] == f"{max_after * 1e3:.3f}", (name, j, cells[4], max_after)
            assert cells[5] == f"{u_max:.2f}", (name, j, cells[5], u_max)
            assert math.isclose(float(cells[6]), joint["gain_max_rel_change"], rel_tol=0.05,
                                abs_tol=1e-12)
    assert controllers == {"neuro_pid/paper", "neuro_pid/normalized"}
    assert len(rows) == 4

    # The output pasted into the doc is the output of the example as it stands.
    assert _normalized(printed) == _normalized(pasted), (
        f"{DOC}: the ```text block under 'Worked example' is not what the example prints now:\n"
        f"{printed}")
