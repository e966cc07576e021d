"""What the table scripts share (ablation_table.py, reproduction_table.py): reading a run
directory's summary.json (its schema: idl/summary.proto), and failing with one line on stderr.
Standard library only."""
import json
import os
import sys


def fail(message):
    """Print `message` to stderr and exit 2 (bad input)."""
    print(message, file=sys.stderr)
    sys.exit(2)


def load(run_dir):
    """RUN_DIR/summary.json as a dict; exits 2 naming the script and the file if unreadable."""
    path = f"{run_dir}/summary.json"
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        fail(f"{os.path.basename(sys.argv[0])}: {path}: {e}")
