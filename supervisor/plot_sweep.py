#!/usr/bin/env python3
"""Draws DIR/sweep.png from DIR/sweep.csv (armloop sweep): the RMS tracking error of each joint
over the payload mass, one line per controller and pick time. Without matplotlib it says so and
exits 0; a malformed sweep.csv exits 2 naming the file and line.

    plot_sweep.py DIR
"""
import csv
import math
import sys


def fail(message):
    print(message, file=sys.stderr)
    sys.exit(2)


def main(argv):
    if len(argv) != 2:
        fail(__doc__.strip())
    path = f"{argv[1]}/sweep.csv"
    try:
        with open(path) as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        fail(f"plot_sweep: {path}: {e}")
    if not rows:
        fail(f"plot_sweep: {path}: no runs")
    joints = sorted(int(k[3:]) for k in rows[0] if k.startswith("rms"))
    try:
        for line, r in enumerate(rows, start=2):
            for k in ["payload_kg", "pick_time_s"] + [f"rms{j}" for j in joints]:
                r[k] = float(r[k])
    except ValueError:
        fail(f"plot_sweep: {path}:{line}: not a number in column {k}")
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("plot_sweep: matplotlib not available: figures skipped", file=sys.stderr)
        return
    fig, axes = plt.subplots(len(joints), 1, figsize=(8, 2.6 * len(joints)), sharex=True,
                             squeeze=False)
    groups = {}
    for r in rows:
        groups.setdefault((r["controller"], r["pick_time_s"]), []).append(r)
    for ax, j in zip(axes[:, 0], joints):
        for (controller, pick), rs in sorted(groups.items()):
            rs = sorted(rs, key=lambda r: r["payload_kg"])
            label = controller if math.isnan(pick) else f"{controller}, pick at {pick:g} s"
            ax.plot([r["payload_kg"] for r in rs], [1e3 * r[f"rms{j}"] for r in rs], marker="o",
                    label=label)
        ax.set_ylabel(f"joint {j} RMS [mrad]")
        ax.grid(alpha=0.3)
        ax.set_yscale("log")
    axes[0, 0].legend(fontsize=8)
    axes[-1, 0].set_xlabel("payload [kg]")
    fig.suptitle("armloop sweep: RMS tracking error over the payload")
    fig.tight_layout()
    out = f"{argv[1]}/sweep.png"
    fig.savefig(out, dpi=110)
    print(out)


if __name__ == "__main__":
    main(sys.argv)
