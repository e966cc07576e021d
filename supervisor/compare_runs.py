#!/usr/bin/python3
"""Overlay the tracking errors of several armloop runs.

Usage: compare_runs.py OUT.png RUN_DIR [RUN_DIR ...]

Draws one panel per joint with the error q_i - qd_i over time of every run, labelled by the
run's summary.json "controller" (or the directory name), writes OUT.png and prints its path.
Runs with fewer joints are simply absent from the extra panels.

Exit codes: 0 on success, also when matplotlib or numpy is missing (the figure is then skipped);
2 on bad input (a missing or malformed record.csv or events.csv).
"""

import os
import sys

sys.dont_write_bytecode = True  # leave no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plot_run  # noqa: E402  (sibling module; its readers need only the standard library)

PROG = "compare_runs"


class Run:
    """One run directory: its label, joint count, record columns and events."""

    def __init__(self, run_dir):
        self.dir = run_dir
        if not os.path.isdir(run_dir):
            raise plot_run.InputError(f"{run_dir}: not a directory")
        self.n, self.data = plot_run.load_record(run_dir)
        self.events = plot_run.load_events(run_dir)
        summary = plot_run.load_summary(run_dir)
        self.name = os.path.basename(os.path.normpath(run_dir))
        self.label = str(summary["controller"]) if summary.get("controller") else self.name
        self.scenario = str(summary["scenario"]) if summary.get("scenario") else None


def disambiguate(runs):
    """Append the directory name to labels that several runs share."""
    labels = [run.label for run in runs]
    for run in runs:
        if labels.count(run.label) > 1 and run.label != run.name:
            run.label = f"{run.label} ({run.name})"


def event_times(runs):
    """Return the sorted distinct event times of all runs, with one label each."""
    seen = {}
    for run in runs:
        for event in run.events:
            seen.setdefault(event["t"], event)
    return [seen[t] for t in sorted(seen)]


def plot_overlay(np, plt, runs, path):
    """Write the overlay figure: one panel per joint, one error curve per run."""
    n = max(run.n for run in runs)
    scenarios = {run.scenario for run in runs}
    title = "Tracking error comparison"
    if len(scenarios) == 1 and None not in scenarios:
        title += f": {scenarios.pop()}"
    fig, axes = plot_run.make_panels(plt, n, title)
    events = event_times(runs)
    for i, ax in enumerate(axes, start=1):
        for r, run in enumerate(runs):
            if run.n < i:
                continue
            t = np.asarray(run.data["t"])
            e = np.asarray(run.data[f"q{i}"]) - np.asarray(run.data[f"qd{i}"])
            style = plot_run.LINE_STYLES[r % len(plot_run.LINE_STYLES)]
            ax.plot(t, e, linestyle=style, color=f"C{r % 10}", linewidth=1.3, label=run.label)
        plot_run.draw_events(ax, events)
        ax.axhline(0.0, color="0.6", linewidth=0.8)
        ax.set_ylabel(f"$e_{i} = q_{i} - q_{{d{i}}}$ [rad]")
        ax.legend(loc="best")
    plot_run.label_events(axes[0], events)
    out_dir = os.path.dirname(os.path.abspath(path))
    os.makedirs(out_dir, exist_ok=True)
    plot_run.save(plt, fig, path)


def fail(message):
    """Print a one-line error to stderr and exit 2."""
    print(f"{PROG}: error: {message}", file=sys.stderr)
    sys.exit(2)


def main(argv):
    """Parse arguments, read every run and write the overlay."""
    if len(argv) == 2 and argv[1] in ("-h", "--help"):
        print(__doc__.strip().splitlines()[2], file=sys.stderr)
        return 0
    if len(argv) < 3:
        print(__doc__.strip().splitlines()[2], file=sys.stderr)
        return 2
    out_path, run_dirs = argv[1], argv[2:]
    if not out_path.lower().endswith(".png"):
        fail(f"{out_path}: output file must end in .png")
    try:
        runs = [Run(run_dir) for run_dir in run_dirs]
    except plot_run.InputError as e:
        fail(str(e))
    disambiguate(runs)
    libs = plot_run.import_plotting()
    if libs is None:
        print(f"{PROG}: matplotlib not available: figures skipped", file=sys.stderr)
        return 0
    np, plt = libs
    plot_overlay(np, plt, runs, out_path)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
