#!/usr/bin/env python3
"""Markdown table, one row per run directory: RMS and max-after-transient tracking error, settle
time after each event, adaptation share, gain drift, and the one-step model error against the
persistence predictor's, per joint ("j1 / j2 / ..."). Reads only summary.json (standard library).

    reproduction_table.py RUN_DIR [RUN_DIR ...]
"""
import os
import sys

sys.dont_write_bytecode = True  # leave no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from summary_io import fail, load  # noqa: E402  (sibling module, installed beside this one)


def per_joint(joints, key, scale=1.0, fmt="{:.3f}"):
    cells = []
    for j in joints:
        v = j.get(key)
        cells.append("-" if v is None else fmt.format(scale * v))
    return " / ".join(cells)


def main(argv):
    if len(argv) < 2:
        fail(__doc__.strip())
    head = ["run", "controller", "RMS [mrad]", "max after transient [mrad]", "settle [s]",
            "adaptation share", "gain drift", "model RMS [µrad]", "persistence RMS [µrad]"]
    print("| " + " | ".join(head) + " |")
    print("|" + " --- |" * len(head))
    for path in argv[1:]:
        s = load(path)
        joints = s["joints"]
        settle = " / ".join("never" if e.get("settle_time_s") is None
                            else f"{e['settle_time_s']:.3f}" for e in s.get("events", [])) or "-"
        print("| " + " | ".join([
            s["scenario"], s["controller"],
            per_joint(joints, "rms_error", 1e3),
            per_joint(joints, "max_abs_error_after_transient", 1e3),
            settle,
            per_joint(joints, "adaptation_active_fraction", 1.0, "{:.2f}"),
            per_joint(joints, "gain_max_rel_change", 1.0, "{:.2g}"),
            per_joint(joints, "model_rms_error", 1e6, "{:.3g}"),
            per_joint(joints, "persistence_rms_error", 1e6, "{:.3g}"),
        ]) + " |")


if __name__ == "__main__":
    main(sys.argv)
