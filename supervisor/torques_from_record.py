#!/usr/bin/python3
"""The applied torques of a run, as armloop-plant-sim reads them (README, "Open-loop replay").

    supervisor/torques_from_record.py RUN_DIR > torques.csv

Writes 't,tau1,...,taun' from RUN_DIR/record.csv: each step's applied torque u_i (the record's
u columns, N·m), one row per step. Replayed open loop from the run's initial state with its payload
changes, they give the run's joint angles back (tests/supervisor/table_scripts_test.sh).
Exits 2 with a message when the record is missing or has no u columns.
"""
import csv
import re
import sys


def main(argv):
    if len(argv) != 2:
        sys.stderr.write(__doc__)
        return 2
    path = argv[1].rstrip("/") + "/record.csv"
    try:
        f = open(path, newline="")
    except OSError as e:
        sys.stderr.write("torques_from_record: %s: %s\n" % (path, e.strerror))
        return 2
    with f:
        rows = csv.reader(f)
        header = next(rows, None)
        if header is None or "t" not in header:
            sys.stderr.write("torques_from_record: %s: no header with a t column\n" % path)
            return 2
        joints = sorted(int(m.group(1)) for c in header if (m := re.fullmatch(r"u(\d+)", c)))
        if not joints:
            sys.stderr.write("torques_from_record: %s: no u1..un columns\n" % path)
            return 2
        t = header.index("t")
        cols = [header.index("u%d" % j) for j in joints]
        out = csv.writer(sys.stdout, lineterminator="\n")
        out.writerow(["t"] + ["tau%d" % j for j in joints])
        for r in rows:
            out.writerow([r[t]] + [r[c] for c in cols])
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
