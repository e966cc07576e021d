#!/usr/bin/env python3
"""Markdown table of run directories against a baseline run: RMS tracking error per joint, its
change against the baseline, the torque total variation as a multiple of the baseline's, and the
adaptation share. Reads only summary.json (standard library only).

    ablation_table.py BASELINE_DIR LABEL=RUN_DIR [LABEL=RUN_DIR ...]
"""
import os
import sys

sys.dont_write_bytecode = True  # leave no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from summary_io import fail, load  # noqa: E402  (sibling module, installed beside this one)


def main(argv):
    if len(argv) < 3 or any("=" not in a for a in argv[2:]):
        fail(__doc__.strip())
    base = load(argv[1])["joints"]
    n = len(base)
    head = ["variant"] + [f"RMS j{i + 1} [mrad]" for i in range(n)] + \
           [f"vs fixed j{i + 1}" for i in range(n)] + [f"TV ratio j{i + 1}" for i in range(n)] + \
           [f"adapt j{i + 1}" for i in range(n)]
    print("| " + " | ".join(head) + " |")
    print("|" + " --- |" * len(head))
    for arg in argv[2:]:
        label, path = arg.rsplit("=", 1)
        joints = load(path)["joints"]
        if len(joints) != n:
            fail(f"ablation_table.py: {path}: {len(joints)} joints, baseline has {n}")
        cells = [label]
        cells += [f"{1e3 * j['rms_error']:.3f}" for j in joints]
        cells += [f"{100 * (j['rms_error'] / b['rms_error'] - 1):+.1f} %"
                  for j, b in zip(joints, base)]
        cells += [f"{j['torque_total_variation'] / b['torque_total_variation']:.2f}"
                  for j, b in zip(joints, base)]
        cells += [f"{j['adaptation_active_fraction']:.2f}" for j in joints]
        print("| " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main(sys.argv)
