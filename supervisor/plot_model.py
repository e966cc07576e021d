#!/usr/bin/python3
"""Draw what a learning controller's model knows against the plant: per joint, the tracking error
of the run (and of a baseline run, if given), and the inertia its model acts on, ½ dt² / sens_model
(record.csv), beside the plant's effective inertia ½ dt² / sens_true (sensitivity.csv of an
in-process run), through the run's events.

Usage: plot_model.py RUN_DIR [BASELINE_DIR] OUT.png

Exit codes: 0 on success, also when matplotlib is missing (the figure is then skipped); 2 on bad
input (a missing or malformed record.csv, sensitivity.csv or events.csv).
"""

import csv
import os
import sys

sys.dont_write_bytecode = True  # leave no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plot_run  # noqa: E402  (sibling module)

PROG = "plot_model"


def load_sensitivity(run_dir, n):
    """Return {column: [float, ...]} of RUN_DIR/sensitivity.csv, or None when there is none."""
    path = os.path.join(run_dir, "sensitivity.csv")
    if not os.path.exists(path):
        return None
    header, rows = plot_run.read_csv_rows(path)
    plot_run.check_header(header, ["t"] + [f"sens_true{i}" for i in range(1, n + 1)], path)
    data = {name: [] for name in header}
    for line, row in rows:
        if len(row) != len(header):
            raise plot_run.InputError(f"{path}:{line}: {len(row)} fields, header has {len(header)}")
        for name, cell in zip(header, row):
            data[name].append(plot_run.parse_float(cell, path, line, name))
    return data


def inertia(np, dt, sensitivity):
    """½ dt² / s, NaN where s is not positive (a model that has the torque's sign wrong)."""
    s = np.asarray(sensitivity, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(s > 0, 0.5 * dt * dt / s, np.nan)


def main(argv):
    if len(argv) not in (3, 4) or argv[1] in ("-h", "--help"):
        print(next(l for l in __doc__.splitlines() if l.startswith("Usage:")), file=sys.stderr)
        sys.exit(0 if len(argv) == 2 and argv[1] in ("-h", "--help") else 2)
    run_dir, out = argv[1], argv[-1]
    baseline_dir = argv[2] if len(argv) == 4 else None
    try:
        n, data = plot_run.load_record(run_dir)
        events = plot_run.load_events(run_dir)
        probe = load_sensitivity(run_dir, n)
        base = None
        if baseline_dir:
            base_n, base = plot_run.load_record(baseline_dir)
            if base_n != n:
                raise plot_run.InputError(f"{baseline_dir}/record.csv: {base_n} joints, "
                                          f"{run_dir} has {n}")
    except plot_run.InputError as e:
        print(f"{PROG}: error: {e}", file=sys.stderr)
        sys.exit(2)
    libs = plot_run.import_plotting()
    if libs is None:
        print(f"{PROG}: matplotlib not available: figures skipped", file=sys.stderr)
        return 0
    np, plt = libs
    summary = plot_run.load_summary(run_dir)
    label = summary.get("controller") or os.path.basename(os.path.normpath(run_dir))
    base_label = None
    if baseline_dir:
        base_label = plot_run.load_summary(baseline_dir).get("controller") or \
            os.path.basename(os.path.normpath(baseline_dir))
    t = np.asarray(data["t"])
    dt = plot_run.time_step(np, t)
    fig, axes = plt.subplots(2, n, figsize=(plot_run.FIG_WIDTH_IN * (1 if n == 1 else 1.4),
                                            2 * plot_run.PANEL_HEIGHT_IN + 0.6),
                             sharex=True, squeeze=False)
    fig.suptitle(f"What the model knows: {plot_run.run_title(summary, run_dir)}")
    for i in range(1, n + 1):
        err, inr = axes[0, i - 1], axes[1, i - 1]
        e = 1e3 * (np.asarray(data[f"q{i}"]) - np.asarray(data[f"qd{i}"]))
        err.plot(t, e, "-", color="C0", linewidth=1.3, label=label)
        if base is not None:
            eb = 1e3 * (np.asarray(base[f"q{i}"]) - np.asarray(base[f"qd{i}"]))
            err.plot(np.asarray(base["t"]), eb, "--", color="C1", linewidth=1.2,
                     label=base_label)
        err.axhline(0.0, color="0.6", linewidth=0.8)
        err.set_ylabel(f"$e_{i}$ [mrad]")
        err.legend(loc="best")
        inr.plot(t, inertia(np, dt, data[f"sens_model{i}"]), "-", color="C0", linewidth=1.3,
                 label="the model's: ½dt² / (∂q̂/∂u)")
        if probe is not None:
            inr.plot(np.asarray(probe["t"]), inertia(np, dt, probe[f"sens_true{i}"]), ":",
                     color="k", linewidth=1.4, label="the plant's: 1 / (M⁻¹)$_{ii}$")
        inr.set_ylabel(f"joint {i} inertia [kg·m²]")
        inr.set_xlabel("time t [s]")
        inr.legend(loc="best")
        for ax in (err, inr):
            plot_run.draw_events(ax, events)
    for i in range(n):
        plot_run.label_events(axes[0, i], events)
    out_dir = os.path.dirname(os.path.abspath(out))
    os.makedirs(out_dir, exist_ok=True)
    plot_run.save(plt, fig, out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
