#!/usr/bin/python3
"""Overlay the PID gains of several runs of one scenario: per joint, K1/K1(0) of each run (solid)
and K2/K2(0) (dashed) over time, with the first run's events: how an adaptation rule's gains go
through a pick and a drop, one rule against another (docs/method.md, "Un-learning").

Usage: plot_gains.py OUT.png LABEL=RUN_DIR [LABEL=RUN_DIR ...]   (split at the last "=")

Exit codes: 0 on success, also when matplotlib is missing (the figure is then skipped); 2 on bad
input (a missing or malformed record.csv or events.csv, runs with different joint counts, an
argument without LABEL=).
"""

import os
import sys

sys.dont_write_bytecode = True  # leave no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plot_run  # noqa: E402  (sibling module)

PROG = "plot_gains"


def main(argv):
    if len(argv) < 3 or argv[1] in ("-h", "--help"):
        print(next(l for l in __doc__.splitlines() if l.startswith("Usage:")), file=sys.stderr)
        sys.exit(0 if len(argv) == 2 and argv[1] in ("-h", "--help") else 2)
    out = argv[1]
    runs = []
    try:
        for arg in argv[2:]:
            label, sep, run_dir = arg.rpartition("=")  # a label may hold "="
            if not sep or not label or not run_dir:
                raise plot_run.InputError(f"'{arg}': expected LABEL=RUN_DIR")
            n, data = plot_run.load_record(run_dir)
            if runs and n != runs[0][1]:
                raise plot_run.InputError(f"{run_dir}/record.csv: {n} joints, "
                                          f"{runs[0][3]} has {runs[0][1]}")
            runs.append((label, n, data, run_dir))
        events = plot_run.load_events(runs[0][3])
    except plot_run.InputError as e:
        print(f"{PROG}: error: {e}", file=sys.stderr)
        sys.exit(2)
    libs = plot_run.import_plotting()
    if libs is None:
        print(f"{PROG}: matplotlib not available: figures skipped", file=sys.stderr)
        return 0
    np, plt = libs
    n = runs[0][1]
    title = plot_run.run_title(plot_run.load_summary(runs[0][3]), runs[0][3])
    fig, axes = plot_run.make_panels(plt, n, f"PID gains: {title}")
    for i, ax in enumerate(axes, start=1):
        for c, (label, _, data, _) in enumerate(runs):
            t = np.asarray(data["t"])
            for s, style in ((1, "-"), (2, "--")):
                curve, name = plot_run.gain_curve(np, data[f"k{s}_{i}"], f"k{s}")
                ax.plot(t, curve, linestyle=style, color=f"C{c}", linewidth=1.3,
                        label=f"{name}, {label}")
        plot_run.draw_events(ax, events)
        ax.set_ylabel(f"joint {i}: $K/K(0)$")
        ax.legend(loc="best", fontsize="small")
    plot_run.label_events(axes[0], events)
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
    plot_run.save(plt, fig, out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
