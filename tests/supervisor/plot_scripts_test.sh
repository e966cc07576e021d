#!/usr/bin/env bash
# Checks supervisor/plot_run.py and supervisor/compare_runs.py on synthetic run directories:
# the figures are written as PNG files, n joints work, bad input exits 2 naming the file, and a
# missing matplotlib skips the figures with exit 0.
# Usage: plot_scripts_test.sh SOURCE_ROOT
set -euo pipefail
src=$1
py=/usr/bin/python3
plot_run="$src/supervisor/plot_run.py"
compare_runs="$src/supervisor/compare_runs.py"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

fail() {
  echo "plot_scripts: FAIL: $*" >&2
  exit 1
}

# make_run DIR N_JOINTS CONTROLLER NAN_QHAT(0|1): a synthetic run of 500 steps of 2 ms.
make_run() {
  "$py" - "$@" <<'EOF'
import json, math, os, sys

out, n, controller, nan_qhat = sys.argv[1], int(sys.argv[2]), sys.argv[3], sys.argv[4] == "1"
os.makedirs(out, exist_ok=True)
dt, rows = 0.002, 500
fields = ("q", "qdot", "qd", "qhat", "u", "k1_", "k2_", "k3_", "adapt", "qmeas", "qdotmeas",
          "em", "eu", "sens_model")
header = ["t"] + [f"{f}{i}" for i in range(1, n + 1) for f in fields] + ["payload_kg"]
with open(os.path.join(out, "record.csv"), "w") as f:
    f.write(",".join(header) + "\n")
    for k in range(rows):
        t = k * dt
        row = [t]
        for i in range(1, n + 1):
            w = 2 * math.pi / 0.8
            qd = -0.8 + 0.8 * math.sin(w * t - math.pi / 2) * (-1) ** i
            e = 0.05 * i * math.exp(-t / 0.2) * math.cos(15 * t)
            q = qd + e
            qhat = float("nan") if nan_qhat else q + 0.003 * math.sin(40 * t)
            s = 1 + 0.3 * (1 - math.exp(-t / 0.3)) * i
            gains = [-12000 * s, -160 / s, -300000 * (2 - s)]
            adapt = 1 if 0.2 < t < 0.7 else 0
            row += [q, 0.8 * w * math.cos(w * t), qd, qhat, 10 * e, *gains, adapt, q, 0.0,
                    float("nan") if nan_qhat else qhat - q, 0.0, float("nan")]
        row.append(8.0 if t >= 0.5 else 0.0)
        f.write(",".join("%.17g" % v for v in row) + "\n")
with open(os.path.join(out, "events.csv"), "w") as f:
    f.write("t,step,kind,value,joint\n0.5,250,payload,8,2\n")
with open(os.path.join(out, "summary.json"), "w") as f:
    json.dump({"scenario": "synthetic", "controller": controller,
               "joints": [{"joint": i, "rms_error": 0.01 * i,
                           "max_abs_error_after_transient": 0.02 * i}
                          for i in range(1, n + 1)]}, f)
EOF
}

# is_png FILE: the file exists and starts with the PNG signature.
is_png() {
  [[ -s $1 ]] && [[ $(head -c 4 "$1" | od -An -c | tr -d ' ') == '211PNG' ]]
}

# expect_bad_input RUN_DIR WHAT: plot_run.py exits 2 with a message naming record.csv.
expect_bad_input() {
  local rc=0
  "$py" "$plot_run" "$1" > "$tmp/out.txt" 2> "$tmp/err.txt" || rc=$?
  [[ $rc -eq 2 ]] || fail "$2: exit code $rc, expected 2"
  grep -q "$1/record.csv" "$tmp/err.txt" || fail "$2: message does not name the file: $(cat "$tmp/err.txt")"
  [[ $(wc -l < "$tmp/err.txt") -eq 1 ]] || fail "$2: message is not one line"
}

make_run "$tmp/neuro" 2 neuro_pid 0
make_run "$tmp/fixed" 2 fixed_pid 1
make_run "$tmp/three" 3 neuro_pid 0

# Figures of one run, for 2 and 3 joints and with an all-NaN model output.
for run in neuro fixed three; do
  "$py" "$plot_run" "$tmp/$run" > "$tmp/out.txt" || fail "plot_run.py $run failed"
  for fig in tracking errors gains; do
    is_png "$tmp/$run/$fig.png" || fail "$run/$fig.png missing or not a PNG"
    grep -qx "$tmp/$run/$fig.png" "$tmp/out.txt" || fail "$run/$fig.png path not printed"
  done
done

# Overlay of several runs, one of them with three joints.
"$py" "$compare_runs" "$tmp/overlay.png" "$tmp/neuro" "$tmp/fixed" "$tmp/three" > "$tmp/out.txt" \
  || fail "compare_runs.py failed"
is_png "$tmp/overlay.png" || fail "overlay.png missing or not a PNG"
grep -qx "$tmp/overlay.png" "$tmp/out.txt" || fail "overlay.png path not printed"

# Bad input: a missing column, a non-numeric value, no record.csv at all.
mkdir -p "$tmp/nocol" "$tmp/nonnum" "$tmp/norecord"
cut -d, -f3 --complement "$tmp/neuro/record.csv" > "$tmp/nocol/record.csv"
sed '7s/^[^,]*,[^,]*,/0.01,abc,/' "$tmp/neuro/record.csv" > "$tmp/nonnum/record.csv"
expect_bad_input "$tmp/nocol" "missing column"
grep -q "qdot1" "$tmp/err.txt" || fail "missing column: message does not name qdot1"
expect_bad_input "$tmp/nonnum" "non-numeric value"
grep -q "record.csv:7:" "$tmp/err.txt" || fail "non-numeric value: message lacks the line number"
expect_bad_input "$tmp/norecord" "missing record.csv"
rc=0
"$py" "$compare_runs" "$tmp/bad.png" "$tmp/neuro" "$tmp/nonnum" > /dev/null 2> "$tmp/err.txt" || rc=$?
[[ $rc -eq 2 ]] && grep -q "$tmp/nonnum/record.csv" "$tmp/err.txt" \
  || fail "compare_runs.py on bad input: exit $rc, $(cat "$tmp/err.txt")"

# Without matplotlib the figures are skipped with exit 0.
mkdir -p "$tmp/nompl/matplotlib" "$tmp/skip"
echo 'raise ImportError("no matplotlib here")' > "$tmp/nompl/matplotlib/__init__.py"
cp "$tmp/neuro/record.csv" "$tmp/skip/"
PYTHONPATH="$tmp/nompl" "$py" "$plot_run" "$tmp/skip" > /dev/null 2> "$tmp/err.txt" \
  || fail "plot_run.py without matplotlib did not exit 0"
grep -qx "plot_run: matplotlib not available: figures skipped" "$tmp/err.txt" \
  || fail "plot_run.py without matplotlib: $(cat "$tmp/err.txt")"
[[ ! -e $tmp/skip/tracking.png ]] || fail "plot_run.py without matplotlib wrote a figure"
PYTHONPATH="$tmp/nompl" "$py" "$compare_runs" "$tmp/skip.png" "$tmp/skip" > /dev/null \
  2> "$tmp/err.txt" || fail "compare_runs.py without matplotlib did not exit 0"
grep -q "matplotlib not available: figures skipped" "$tmp/err.txt" \
  || fail "compare_runs.py without matplotlib: $(cat "$tmp/err.txt")"

echo "plot_scripts: all checks passed"
