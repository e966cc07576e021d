#!/usr/bin/env bash
# The README's open-loop replay, whole: the torques of an in-process payload run
# (supervisor/torques_from_record.py), replayed through armloop-plant-sim from the run's initial
# state with its payload changes, give the run's joint angles back (to rounding: the run's first
# state carries q̇ ≈ 6e-17 where the replay starts from 0). Bad input exits 2.
#   torque_replay_test.sh ARMLOOP PLANT_SIM SOURCE_DIR
set -euo pipefail
armloop=$1
sim=$2
src=$(cd "$3" && pwd)
py=/usr/bin/python3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "torque_replay: FAIL: $*" >&2; exit 1; }
"$armloop" run --mode inprocess --no-figures "$src/supervisor/scenarios/payload.textproto" \
  --out "$tmp/run" > /dev/null
"$py" "$src/supervisor/torques_from_record.py" "$tmp/run" > "$tmp/torques.csv"
[[ $(head -1 "$tmp/torques.csv") == "t,tau1,tau2" ]] || fail "header $(head -1 "$tmp/torques.csv")"
# The scenario's start (q1 = -1.57, q2 = 0) and payload events (8 kg at 2 s, 0 at 4.2 s).
"$sim" --q1 -1.57 --q2 0 --payload 2.0:8 4.2:0 < "$tmp/torques.csv" > "$tmp/states.csv"
out=$("$py" - "$tmp/run/record.csv" "$tmp/states.csv" << 'PY'
import csv, sys
rec = list(csv.DictReader(open(sys.argv[1])))
sim = list(csv.DictReader(open(sys.argv[2])))
if len(sim) != len(rec) + 1:
    sys.exit("%d replayed states for %d steps" % (len(sim), len(rec)))
worst = max(abs(float(r["q%d" % j]) - float(s["q%d" % j])) for r, s in zip(rec, sim) for j in (1, 2))
if worst > 1e-9:
    sys.exit("the replay departs from the run by %.3g rad" % worst)
print("%d steps replayed, max |q_replay - q_run| = %.2g rad" % (len(rec), worst))
PY
) || fail "$out"
rc=0
"$py" "$src/supervisor/torques_from_record.py" "$tmp/nothing" > /dev/null 2> "$tmp/err" || rc=$?
[[ $rc -eq 2 ]] && grep -q "record.csv" "$tmp/err" || fail "no run directory: exit $rc, $(cat "$tmp/err")"
echo "torque_replay: $out"
