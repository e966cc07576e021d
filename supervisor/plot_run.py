#!/usr/bin/python3
"""Draw the figures of one armloop run, in the style of Figs 3-5 of Topalov, Kaynak and Shakev.

Usage: plot_run.py RUN_DIR

Reads RUN_DIR/record.csv (required), RUN_DIR/events.csv and RUN_DIR/summary.json (both optional)
and writes RUN_DIR/tracking.png, RUN_DIR/errors.png and RUN_DIR/gains.png, printing each path.

Exit codes: 0 on success, also when matplotlib or numpy is missing (figures are then skipped);
2 on bad input (missing or malformed record.csv or events.csv).

The reading functions use the standard library only, so compare_runs.py can import this module
on a machine without matplotlib.
"""

import csv
import json
import os
import sys

PROG = "plot_run"

# Per-joint column block of record.csv, in order; "{i}" is the 1-based joint index.
JOINT_FIELDS = ("q", "qdot", "qd", "qhat", "u", "k1_", "k2_", "k3_", "adapt", "qmeas",
                "qdotmeas", "em", "eu", "sens_model")
EVENT_FIELDS = ("t", "step", "kind", "value", "joint")

# Line styles for joints (and runs) 1, 2, 3, ...: joint 1 solid, joint 2 dashed, as the paper.
LINE_STYLES = ("-", "--", "-.", ":", (0, (5, 1, 1, 1, 1, 1)), (0, (1, 3)), (0, (8, 2)))

DPI = 110
PANEL_HEIGHT_IN = 2.5
FIG_WIDTH_IN = 8.0


class InputError(Exception):
    """Bad input: the message names the file (and the line when known)."""


def joint_columns(i):
    """Return the record.csv column names of joint i (1-based)."""
    return [f"{field}{i}" for field in JOINT_FIELDS]


def count_joints(header):
    """Return n, the number of joints: the largest n such that q1..qn are all in the header."""
    names = set(header)
    n = 0
    while f"q{n + 1}" in names:
        n += 1
    return n


def parse_float(text, path, line, column):
    """Parse one CSV cell as a float ('nan' and 'inf' allowed), or raise InputError."""
    try:
        return float(text)
    except ValueError:
        raise InputError(f"{path}:{line}: column '{column}': '{text}' is not a number") from None


def read_csv_rows(path):
    """Return (header, [(line_number, row), ...]) of a CSV file, skipping blank lines."""
    try:
        with open(path, newline="", encoding="utf-8") as f:
            reader = csv.reader(f)
            header = next(reader, None)
            rows = [(reader.line_num, row) for row in reader if row]
    except OSError as e:
        raise InputError(f"{path}: cannot read: {e.strerror}") from None
    except (csv.Error, UnicodeDecodeError) as e:
        raise InputError(f"{path}: not a valid CSV file: {e}") from None
    if header is None:
        raise InputError(f"{path}: empty file (no header line)")
    return [name.strip() for name in header], rows


def check_header(header, required, path):
    """Raise InputError if the header has duplicate names or lacks a required column."""
    seen = set()
    for name in header:
        if name in seen:
            raise InputError(f"{path}:1: duplicate column '{name}'")
        seen.add(name)
    missing = [name for name in required if name not in seen]
    if missing:
        shown = ", ".join(missing[:5]) + (", ..." if len(missing) > 5 else "")
        raise InputError(f"{path}:1: missing column(s): {shown}")


def load_record(run_dir):
    """Read RUN_DIR/record.csv into (n_joints, {column: [float, ...]}).

    Every documented column (t, the per-joint block of each joint, payload_kg) must be present;
    extra columns are ignored. Raises InputError on bad input.
    """
    path = os.path.join(run_dir, "record.csv")
    header, rows = read_csv_rows(path)
    n = count_joints(header)
    if n == 0:
        raise InputError(f"{path}:1: no joint columns (expected q1, qdot1, ...)")
    required = ["t"] + [c for i in range(1, n + 1) for c in joint_columns(i)] + ["payload_kg"]
    check_header(header, required, path)
    if not rows:
        raise InputError(f"{path}: no data rows")
    index = {name: header.index(name) for name in required}
    data = {name: [] for name in required}
    for line, row in rows:
        if len(row) != len(header):
            raise InputError(f"{path}:{line}: {len(row)} fields, header has {len(header)}")
        for name, col in index.items():
            data[name].append(parse_float(row[col].strip(), path, line, name))
    return n, data


def load_events(run_dir):
    """Read RUN_DIR/events.csv into a list of dicts (t, step, kind, value, joint).

    A missing file means no events. Raises InputError on a malformed file.
    """
    path = os.path.join(run_dir, "events.csv")
    if not os.path.exists(path):
        return []
    header, rows = read_csv_rows(path)
    check_header(header, EVENT_FIELDS, path)
    index = {name: header.index(name) for name in EVENT_FIELDS}
    events = []
    for line, row in rows:
        if len(row) != len(header):
            raise InputError(f"{path}:{line}: {len(row)} fields, header has {len(header)}")
        cell = {name: row[col].strip() for name, col in index.items()}
        events.append({
            "t": parse_float(cell["t"], path, line, "t"),
            "step": cell["step"],
            "kind": cell["kind"],
            "value": cell["value"],
            "joint": cell["joint"],
        })
    return events


def load_summary(run_dir):
    """Read RUN_DIR/summary.json as a dict; {} if missing, with a warning if unreadable."""
    path = os.path.join(run_dir, "summary.json")
    if not os.path.exists(path):
        return {}
    try:
        with open(path, encoding="utf-8") as f:
            summary = json.load(f)
    except (OSError, ValueError) as e:
        print(f"{PROG}: warning: {path}: ignored ({e})", file=sys.stderr)
        return {}
    return summary if isinstance(summary, dict) else {}


def run_title(summary, run_dir):
    """Return a figure title from the summary's scenario and controller, or the directory name."""
    parts = [str(summary[key]) for key in ("scenario", "controller") if summary.get(key)]
    return " / ".join(parts) if parts else os.path.basename(os.path.normpath(run_dir))


# Short names of the plant's safe-hold transitions (events.csv), which carry a joint.
FAULT_EVENT_NAMES = {"joint_lost": "lost", "handover": "handover", "joint_live": "live"}


def event_label(event):
    """Return a short text for an event: 'payload 8 kg', 'j1 lost', 'j1 live', or 'kind value'."""
    kind, value, joint = event["kind"], event["value"], str(event.get("joint", "0"))
    if kind == "payload":
        return f"payload {value} kg"
    if kind in FAULT_EVENT_NAMES:
        return f"j{joint} {FAULT_EVENT_NAMES[kind]}" if joint not in ("", "0") else FAULT_EVENT_NAMES[kind]
    return f"{kind} {value}".strip()


def import_plotting():
    """Return (numpy, pyplot) with the Agg backend, or None if either cannot be imported."""
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        import numpy as np
    except ImportError:
        return None
    plt.rcParams.update({"font.size": 10, "axes.titlesize": 11, "axes.labelsize": 10,
                         "legend.fontsize": 9, "axes.grid": True, "grid.alpha": 0.3})
    return np, plt


def time_step(np, t):
    """Return the plant step dt: the median spacing of t (0 for a single row)."""
    return float(np.median(np.diff(t))) if len(t) > 1 else 0.0


# Event labels sit above the axes, in at most this many rows (the data stays clear of them).
EVENT_LABEL_ROWS = 3
EVENT_LABEL_ROW_PT = 10.5  # row height in points, for the 8 pt labels
EVENT_LABEL_GAP_PX = 4     # the least horizontal space between two labels of one row


def draw_events(ax, events):
    """Draw a vertical dotted line at each event time."""
    for event in events:
        ax.axvline(event["t"], color="0.35", linestyle=":", linewidth=1.2)


def label_events(ax, events):
    """Label the events above the axes; call it last, when every panel of the figure is drawn.

    Labels never overlap: each takes the lowest row where it clears the previous label by
    EVENT_LABEL_GAP_PX; a label that fits in none of EVENT_LABEL_ROWS rows is left out, and a
    note at the axes' lower right says how many (every event stays a line, and is in events.csv).
    Returns the label artists drawn.
    """
    if not events:
        return []
    fig = ax.figure
    fig.tight_layout()  # the axes' final width (the labels above change only its height)
    renderer = fig.canvas.get_renderer()
    x0, x1 = ax.get_xlim()
    row_end = [-float("inf")] * EVENT_LABEL_ROWS  # right edge of each row's last label, pixels
    drawn, omitted = [], 0
    for event in sorted(events, key=lambda e: e["t"]):
        if not x0 <= event["t"] <= x1:
            continue
        left = ax.transData.transform((event["t"], 0.0))[0]
        row = next((r for r in range(EVENT_LABEL_ROWS) if left >= row_end[r] + EVENT_LABEL_GAP_PX),
                   None)
        if row is None:
            omitted += 1
            continue
        text = ax.annotate(event_label(event), xy=(event["t"], 1.0),
                           xycoords=("data", "axes fraction"),
                           xytext=(0, 2 + row * EVENT_LABEL_ROW_PT), textcoords="offset points",
                           ha="left", va="bottom", fontsize=8, color="0.25", annotation_clip=False)
        row_end[row] = text.get_window_extent(renderer).x1
        drawn.append(text)
    if omitted:
        ax.annotate(f"+{omitted} more event{'s' if omitted > 1 else ''} (events.csv)",
                    xy=(1.0, 0.0), xycoords="axes fraction", xytext=(-3, 3),
                    textcoords="offset points", ha="right", va="bottom", fontsize=8, color="0.25",
                    bbox={"boxstyle": "round,pad=0.2", "fc": "white", "ec": "0.7", "alpha": 0.9})
    return drawn


def make_panels(plt, n, title):
    """Return (fig, axes list) with n stacked panels sharing the time axis."""
    fig, axes = plt.subplots(n, 1, figsize=(FIG_WIDTH_IN, PANEL_HEIGHT_IN * n + 0.4), sharex=True,
                             squeeze=False)
    fig.suptitle(title)
    axes = list(axes[:, 0])
    axes[-1].set_xlabel("time t [s]")
    return fig, axes


def save(plt, fig, path):
    """Lay out, write and close a figure; print its path."""
    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    print(path)


def plot_tracking(np, plt, n, data, events, title, path):
    """tracking.png: per joint, actual q (solid), desired qd (dashed), model qhat (dash-dot)."""
    t = np.asarray(data["t"])
    dt = time_step(np, t)
    fig, axes = make_panels(plt, n, f"Tracking: {title}")
    for i, ax in enumerate(axes, start=1):
        ax.plot(t, data[f"q{i}"], "-", color="C0", linewidth=1.4, label=f"actual $q_{i}$")
        ax.plot(t, data[f"qd{i}"], "--", color="k", linewidth=1.2, label=f"desired $q_{{d{i}}}$")
        qhat = np.asarray(data[f"qhat{i}"])
        if np.isfinite(qhat).any():
            # qhat on row k predicts q at step k+1.
            ax.plot(t + dt, qhat, "-.", color="C3", linewidth=1.1,
                    label=f"model $\\hat{{q}}_{i}$")
        draw_events(ax, events)
        ax.set_ylabel(f"joint {i} [rad]")
        ax.legend(loc="best")
    label_events(axes[0], events)
    save(plt, fig, path)


def plot_errors(np, plt, n, data, events, summary, title, path):
    """errors.png: all joints' position errors e_i = q_i - qd_i on one axes."""
    t = np.asarray(data["t"])
    rms = {j.get("joint"): j.get("rms_error") for j in summary.get("joints", [])
           if isinstance(j, dict)}
    fig, ax = plt.subplots(figsize=(FIG_WIDTH_IN, 3.5))
    for i in range(1, n + 1):
        e = np.asarray(data[f"q{i}"]) - np.asarray(data[f"qd{i}"])
        label = f"$e_{i} = q_{i} - q_{{d{i}}}$"
        if isinstance(rms.get(i), (int, float)):
            label += f" (RMS {rms[i]:.3g} rad)"
        ax.plot(t, e, linestyle=LINE_STYLES[(i - 1) % len(LINE_STYLES)], color=f"C{i - 1}",
                linewidth=1.3, label=label)
    draw_events(ax, events)
    ax.axhline(0.0, color="0.6", linewidth=0.8)
    fig.suptitle(f"Position errors: {title}")  # the axes' top is the event labels'
    ax.set_xlabel("time t [s]")
    ax.set_ylabel("error [rad]")
    ax.legend(loc="best")
    label_events(ax, events)
    save(plt, fig, path)


def gain_curve(np, values, name):
    """Return (curve, label): the gain relative to its initial value, or raw if K(0) is 0/nan."""
    k = np.asarray(values)
    k0 = k[0]
    if np.isfinite(k0) and k0 != 0.0:
        return k / k0, f"$K_{name[1]}/K_{name[1]}(0)$"
    return k, f"$K_{name[1]}$ (raw)"


def shade_adaptation(np, ax, t, adapt):
    """Shade lightly the time where adapt == 1, without changing the y limits."""
    adapting = np.nan_to_num(np.asarray(adapt)) > 0.5
    if not adapting.any():
        return
    ax.set_ylim(ax.get_ylim())  # freeze: the shading spans the axes height, not data
    ax.fill_between(t, 0, 1, where=adapting, step="post", color="C2", alpha=0.15, linewidth=0,
                    transform=ax.get_xaxis_transform(), label="adaptation on", zorder=0)


def plot_gains(np, plt, n, data, events, title, path):
    """gains.png: per joint, K1..K3 relative to their initial values; adaptation time shaded."""
    t = np.asarray(data["t"])
    fig, axes = make_panels(plt, n, f"PID gains: {title}")
    for i, ax in enumerate(axes, start=1):
        for s, style in zip((1, 2, 3), ("-", "--", "-.")):
            curve, label = gain_curve(np, data[f"k{s}_{i}"], f"k{s}")
            ax.plot(t, curve, linestyle=style, color=f"C{s - 1}", linewidth=1.3, label=label)
        shade_adaptation(np, ax, t, data[f"adapt{i}"])
        draw_events(ax, events)
        ax.set_ylabel(f"joint {i}: $K/K(0)$")
        ax.legend(loc="best")
    label_events(axes[0], events)
    save(plt, fig, path)


def fail(message):
    """Print a one-line error to stderr and exit 2."""
    print(f"{PROG}: error: {message}", file=sys.stderr)
    sys.exit(2)


def main(argv):
    """Parse arguments, read the run and write its three figures."""
    if len(argv) != 2 or argv[1] in ("-h", "--help"):
        print(__doc__.strip().splitlines()[2], file=sys.stderr)
        sys.exit(0 if len(argv) == 2 else 2)
    run_dir = argv[1]
    if not os.path.isdir(run_dir):
        fail(f"{run_dir}: not a directory")
    try:
        n, data = load_record(run_dir)
        events = load_events(run_dir)
    except InputError as e:
        fail(str(e))
    summary = load_summary(run_dir)
    libs = import_plotting()
    if libs is None:
        print(f"{PROG}: matplotlib not available: figures skipped", file=sys.stderr)
        return 0
    np, plt = libs
    title = run_title(summary, run_dir)
    plot_tracking(np, plt, n, data, events, title, os.path.join(run_dir, "tracking.png"))
    plot_errors(np, plt, n, data, events, summary, title, os.path.join(run_dir, "errors.png"))
    plot_gains(np, plt, n, data, events, title, os.path.join(run_dir, "gains.png"))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
