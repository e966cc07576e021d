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
    for r in rows:  # no pick time (the scenario's own): one key, not one NaN per row
        if math.isnan(r["pick_time_s"]):
            r["pick_time_s"] = None
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("plot_sweep: matplotlib not available: figures skipped", file=sys.stderr)
        return
    # Colour: the controller; line style and marker: the pick time, each pick's points set a
    # little apart on the payload axis, so that lines which coincide (the pick time does not
    # matter) stay visible as such. The two keys sit beside the axes, off the data.
    controllers = sorted({r["controller"] for r in rows})
    picks = sorted({r["pick_time_s"] for r in rows}, key=lambda p: (p is None, p or 0.0))
    styles = [("-", "o", 6.5), ("--", "s", 5.0), (":", "^", 5.5), ("-.", "D", 4.0),
              ((0, (5, 1, 1, 1)), "v", 5.5)]
    payloads = sorted({r["payload_kg"] for r in rows})
    spacing = min((b - a for a, b in zip(payloads, payloads[1:])), default=1.0)
    dodge = 0.06 * spacing
    fig, axes = plt.subplots(len(joints), 1, figsize=(10, 2.6 * len(joints) + 0.6), sharex=True,
                             squeeze=False)
    groups = {}
    for r in rows:
        groups.setdefault((r["controller"], r["pick_time_s"]), []).append(r)
    for ax, j in zip(axes[:, 0], joints):
        for (controller, pick), rs in sorted(groups.items(),
                                         key=lambda g: (g[0][0], g[0][1] is None, g[0][1] or 0.0)):
            rs = sorted(rs, key=lambda r: r["payload_kg"])
            c = controllers.index(controller)
            p = picks.index(pick)
            line, marker, size = styles[p % len(styles)]
            offset = (p - (len(picks) - 1) / 2) * dodge
            ax.plot([r["payload_kg"] + offset for r in rs], [1e3 * r[f"rms{j}"] for r in rs],
                    color=f"C{c % 10}", linestyle=line, marker=marker, markersize=size,
                    markerfacecolor="none" if p else f"C{c % 10}", linewidth=1.3)
        ax.set_ylabel(f"joint {j} RMS [mrad]")
        ax.grid(alpha=0.3)
        ax.set_yscale("log")
    axes[-1, 0].set_xlabel("payload [kg]")
    from matplotlib.lines import Line2D
    controller_keys = [Line2D([], [], color=f"C{c % 10}", linewidth=2.5, label=name)
                       for c, name in enumerate(controllers)]
    pick_keys = [Line2D([], [], color="0.3", linestyle=styles[p % len(styles)][0],
                        marker=styles[p % len(styles)][1], markerfacecolor="none" if p else "0.3",
                        label="the scenario's pick" if pick is None else f"pick at {pick:g} s")
                 for p, pick in enumerate(picks)]
    fig.suptitle("armloop sweep: RMS tracking error over the payload")
    fig.tight_layout(rect=(0, 0, 0.72, 1))
    first = fig.legend(handles=controller_keys, title="controller", loc="upper left",
                       bbox_to_anchor=(0.73, 0.93), fontsize=8, title_fontsize=8, frameon=False)
    below = first.get_window_extent(fig.canvas.get_renderer()).transformed(
        fig.transFigure.inverted()).y0  # the pick times' key just under the controllers'
    fig.legend(handles=pick_keys, title="pick time", loc="upper left",
               bbox_to_anchor=(0.73, below - 0.02), fontsize=8, title_fontsize=8, frameon=False)
    fig.add_artist(first)
    out = f"{argv[1]}/sweep.png"
    fig.savefig(out, dpi=110)
    print(out)


if __name__ == "__main__":
    main(sys.argv)
