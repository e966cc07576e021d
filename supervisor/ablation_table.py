#!/usr/bin/env python3
"""Markdown table of run directories against a baseline run: RMS tracking error per joint, its
change against the baseline, the torque total variation as a multiple of the baseline's, and the
adaptation share. Reads only summary.json (standard library only).

    ablation_table.py BASELINE_DIR LABEL=RUN_DIR[,RUN_DIR...] [LABEL=... ...]

A label given several run directories (the seeds of one variant) gets their mean, with the
range over them in brackets for the RMS.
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
        label, paths = arg.rsplit("=", 1)
        runs = [load(p)["joints"] for p in paths.split(",")]
        for path, joints in zip(paths.split(","), runs):
            if len(joints) != n:
                fail(f"ablation_table.py: {path}: {len(joints)} joints, baseline has {n}")

        def mean(i, key):
            return sum(r[i][key] for r in runs) / len(runs)

        cells = [label]
        for i in range(n):
            rms = [1e3 * r[i]["rms_error"] for r in runs]
            cell = f"{sum(rms) / len(rms):.3f}"
            if len(runs) > 1:
                cell += f" [{min(rms):.3f}, {max(rms):.3f}]"
            cells.append(cell)
        cells += [f"{100 * (mean(i, 'rms_error') / base[i]['rms_error'] - 1):+.1f} %"
                  for i in range(n)]
        cells += [f"{mean(i, 'torque_total_variation') / base[i]['torque_total_variation']:.2f}"
                  for i in range(n)]
        cells += [f"{mean(i, 'adaptation_active_fraction'):.2f}" for i in range(n)]
        print("| " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main(sys.argv)
