#!/usr/bin/env bash
# Checks supervisor/plot_run.py, compare_runs.py and plot_gains.py on synthetic run directories:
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

# Gains of several runs overlaid (plot_gains.py): a label may hold "="; bad input exits 2 naming it.
plot_gains="$src/supervisor/plot_gains.py"
"$py" "$plot_gains" "$tmp/gains-overlay.png" "a (τ = 1)=$tmp/neuro" "b=$tmp/fixed" > "$tmp/out.txt" \
  || fail "plot_gains.py failed"
is_png "$tmp/gains-overlay.png" || fail "gains-overlay.png missing or not a PNG"
grep -qx "$tmp/gains-overlay.png" "$tmp/out.txt" || fail "gains-overlay.png path not printed"
rc=0; "$py" "$plot_gains" "$tmp/x.png" "$tmp/neuro" 2> "$tmp/err.txt" || rc=$?
[[ $rc -eq 2 ]] && grep -q "expected LABEL=RUN_DIR" "$tmp/err.txt" || fail "plot_gains without a label: exit $rc"
rc=0; "$py" "$plot_gains" "$tmp/x.png" "a=$tmp/neuro" "b=$tmp/three" 2> "$tmp/err.txt" || rc=$?
[[ $rc -eq 2 ]] && grep -q "3 joints" "$tmp/err.txt" || fail "plot_gains across joint counts: exit $rc"

# Event labels stay readable (issue 21): a 2-link run with a burst of safe-hold transitions (lost,
# handover, live every 0.05-0.12 s) and a payload event. In every figure with labels, no two labels
# overlap, each starts at its event's line, all sit above the axes (off the data), and the labels
# left out for want of room are counted in a note.
make_run "$tmp/dense" 2 neuro_pid 0
"$py" - "$tmp/dense/events.csv" << 'EOF'
import random, sys
random.seed(1)
rows, t = [], 0.05
while t < 0.95:
    k = round(t / 0.002)
    rows += [(t, k, "joint_lost", k - 3, 1), (t + 0.01, k + 5, "handover", 0, 1),
             (t + 0.03, k + 15, "joint_live", 0, 1)]
    t += random.uniform(0.05, 0.12)
rows.append((0.5, 250, "payload", 8, 0))
with open(sys.argv[1], "w") as f:
    f.write("t,step,kind,value,joint\n")
    for r in sorted(rows):
        f.write("%.17g,%d,%s,%g,%d\n" % r)
EOF
"$py" - "$src/supervisor" "$tmp/dense" "$tmp/neuro" << 'EOF' || fail "event labels: see above"
import sys
sys.path.insert(0, sys.argv[1])
import plot_run, compare_runs

np, plt = plot_run.import_plotting()
checked = []


def check(plt_, fig, path):
    """plot_run.save, with the label layout checked first."""
    fig.tight_layout()
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    for ax in fig.axes:
        labels = [a for a in ax.texts if a.get_text() in LABELS]
        notes = [a for a in ax.texts if a.get_text().endswith("(events.csv)")]
        if not labels:
            continue
        boxes = [a.get_window_extent(renderer) for a in labels]
        for i, a in enumerate(boxes):
            for b in boxes[i + 1:]:
                assert not a.overlaps(b), f"{path}: labels overlap: {a} {b}"
        top = ax.get_window_extent(renderer).y1
        assert all(b.y0 >= top for b in boxes), f"{path}: a label inside the axes"
        for a, b in zip(labels, boxes):
            line_x = ax.transData.transform((a.xy[0], 0))[0]
            assert abs(b.x0 - line_x) < 1.5, f"{path}: '{a.get_text()}' not at its line"
        omitted = EVENTS - len(labels)
        if omitted:
            assert len(notes) == 1 and notes[0].get_text().startswith(f"+{omitted} more"), \
                f"{path}: {omitted} labels left out, note {[n.get_text() for n in notes]}"
        else:
            assert not notes, path
        assert "payload 8 kg" in {a.get_text() for a in labels}, f"{path}: payload label"
        checked.append((path, len(labels), omitted))
    real_save(plt_, fig, path)


real_save = plot_run.save
plot_run.save = check
n, data = plot_run.load_record(sys.argv[2])
events = plot_run.load_events(sys.argv[2])
EVENTS = len(events)
LABELS = {plot_run.event_label(e) for e in events}
assert LABELS >= {"j1 lost", "j1 handover", "j1 live", "payload 8 kg"}, LABELS
out = sys.argv[2]
plot_run.plot_tracking(np, plt, n, data, events, "dense", f"{out}/tracking.png")
plot_run.plot_errors(np, plt, n, data, events, {}, "dense", f"{out}/errors.png")
plot_run.plot_gains(np, plt, n, data, events, "dense", f"{out}/gains.png")
runs = [compare_runs.Run(sys.argv[2]), compare_runs.Run(sys.argv[3])]
compare_runs.plot_overlay(np, plt, runs, f"{out}/overlay.png")
assert len(checked) == 4, checked
assert any(o > 0 for _, _, o in checked), f"the burst was expected to need the note: {checked}"
for c in checked:
    print("event labels: %s: %d drawn, %d left out" % c)
EOF

# sweep.png: the keys beside the axes, off the data; every (controller, pick time) a line.
# Also a sweep without pick times (the scenario's own: nan in sweep.csv): one key, one line per
# controller, no offset on the mass axis.
for picks in "1.0 2.0 3.0" nan; do
  dir=$tmp/sweep-${picks%% *}
  "$py" - "$dir" $picks << 'EOF'
import csv, os, sys
os.makedirs(sys.argv[1], exist_ok=True)
with open(os.path.join(sys.argv[1], "sweep.csv"), "w") as f:
    w = csv.writer(f)
    w.writerow(["controller", "payload_kg", "pick_time_s", "rms1", "rms2"])
    for c, base in (("neuro_pid/normalized", 1e-3), ("fixed_pid", 3e-3)):
        for pick in sys.argv[2:]:
            for m in (0, 4, 8, 16):
                w.writerow([c, m, pick, base * (1 + m / 16), base * (1 + m / 20)])
EOF
  "$py" - "$src/supervisor" "$dir" $picks << 'EOF' || fail "sweep.png layout ($picks): see above"
import sys
sys.path.insert(0, sys.argv[1])
import matplotlib
matplotlib.use("Agg")
import matplotlib.figure
import plot_sweep

figs = []
real_savefig = matplotlib.figure.Figure.savefig


def savefig(fig, path, **kw):
    figs.append(fig)
    real_savefig(fig, path, **kw)


matplotlib.figure.Figure.savefig = savefig
plot_sweep.main(["plot_sweep.py", sys.argv[2]])
(fig,) = figs
fig.canvas.draw()
r = fig.canvas.get_renderer()
axes = [ax.get_window_extent(r) for ax in fig.axes]
legends = [legend.get_window_extent(r) for legend in fig.legends]
assert len(legends) == 2, legends
for box in legends:
    assert not any(box.overlaps(a) for a in axes), f"a key covers the data: {box}"
assert not legends[0].overlaps(legends[1]), "the two keys overlap"
picks = len(sys.argv) - 3
assert all(len(ax.lines) == 2 * picks for ax in fig.axes), [len(ax.lines) for ax in fig.axes]
assert len(fig.legends[1].get_texts()) == picks, [t.get_text() for t in fig.legends[1].get_texts()]
if picks == 1:
    assert all(list(line.get_xdata()) == [0, 4, 8, 16] for ax in fig.axes for line in ax.lines)
print("sweep.png (%d pick times): 2 keys beside the axes, %d lines per joint" % (picks, 2 * picks))
EOF
  is_png "$dir/sweep.png" || fail "sweep.png missing or not a PNG"
done

# plot_model.py: the model's inertia against the plant's (sensitivity.csv), with a baseline run.
plot_model="$src/supervisor/plot_model.py"
"$py" - "$tmp/neuro" << 'EOF'
import os, sys
run = sys.argv[1]
with open(os.path.join(run, "sensitivity.csv"), "w") as f:
    f.write("t,sens_true1,sens_true2\n")
    for k in range(500):
        f.write("%.17g,%.17g,%.17g\n" % (k * 0.002, 8e-7 * (1 + k / 500), 4.2e-6))
EOF
"$py" "$plot_model" "$tmp/neuro" "$tmp/fixed" "$tmp/model.png" > "$tmp/out.txt" \
  || fail "plot_model.py failed"
is_png "$tmp/model.png" || fail "model.png missing or not a PNG"
grep -qx "$tmp/model.png" "$tmp/out.txt" || fail "model.png path not printed"
mkdir -p "$tmp/badprobe"
cp "$tmp/neuro/record.csv" "$tmp/badprobe/"
printf 't,sens_true1\n0,1e-6\n' > "$tmp/badprobe/sensitivity.csv"  # joint 2's column missing
rc=0
"$py" "$plot_model" "$tmp/badprobe" "$tmp/bad-model.png" > /dev/null 2> "$tmp/err.txt" || rc=$?
[[ $rc -eq 2 ]] && grep -q "$tmp/badprobe/sensitivity.csv" "$tmp/err.txt" \
  || fail "plot_model.py on a bad sensitivity.csv: exit $rc, $(cat "$tmp/err.txt")"
[[ ! -e $tmp/bad-model.png ]] || fail "plot_model.py wrote a figure from bad input"
rc=0
"$py" "$plot_model" "$tmp/neuro" "$tmp/three" "$tmp/bad-model.png" > /dev/null 2> "$tmp/err.txt" || rc=$?
[[ $rc -eq 2 ]] && grep -q "$tmp/three/record.csv: 3 joints" "$tmp/err.txt" \
  || fail "plot_model.py with a baseline of other joints: exit $rc, $(cat "$tmp/err.txt")"
rc=0
"$py" "$plot_model" > /dev/null 2> "$tmp/err.txt" || rc=$?
[[ $rc -eq 2 ]] && grep -q "^Usage: plot_model.py" "$tmp/err.txt" \
  || fail "plot_model.py without arguments: exit $rc, $(cat "$tmp/err.txt")"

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
