#!/usr/bin/env bash
# armloop diff and armloop sweep on real in-process runs.
#   tools_test.sh ARMLOOP_BINARY SOURCE_ROOT
set -euo pipefail
bin=$1
src=$2
scen="$src/supervisor/scenarios"
py=/usr/bin/python3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() {
  echo "tools: FAIL: $*" >&2
  exit 1
}

# --- diff: identical runs, then a planted difference at step 100, column u2 ---------------------
"$bin" run --mode inprocess "$scen/payload-normalized.textproto" --out "$tmp/a" --no-figures > /dev/null
"$bin" run --mode inprocess "$scen/payload-normalized.textproto" --out "$tmp/b" --no-figures > /dev/null
"$bin" diff "$tmp/a" "$tmp/b" > "$tmp/diff.txt" || fail "identical runs: exit $?"
grep -q "^identical: 2400 steps" "$tmp/diff.txt" || fail "identical runs: $(head -2 "$tmp/diff.txt")"
cp -r "$tmp/b" "$tmp/c"
col=$(head -1 "$tmp/c/record.csv" | tr , '\n' | grep -nx u2 | cut -d: -f1)
awk -F, -v OFS=, -v c="$col" 'NR == 102 { $c = $c + 1e-3 } { print }' "$tmp/b/record.csv" > "$tmp/c/record.csv"
rc=0
"$bin" diff "$tmp/a" "$tmp/c" > "$tmp/diff.txt" || rc=$?
[[ $rc -eq 1 ]] || fail "planted difference: exit $rc, expected 1"
grep -q "first difference at step 100, column u2" "$tmp/diff.txt" || fail "planted difference: $(head -3 "$tmp/diff.txt")"
grep -q "^1 of 2400 common steps differ" "$tmp/diff.txt" || fail "count: $(head -3 "$tmp/diff.txt")"
grep -q "rms_error" "$tmp/diff.txt" || fail "no metric table"
rc=0
"$bin" diff "$tmp/a" "$src" > /dev/null 2> "$tmp/err.txt" || rc=$?
[[ $rc -eq 2 ]] && grep -q "record.csv" "$tmp/err.txt" || fail "not a run directory: exit $rc"

# --- sweep: 2 scenarios x 2 masses x 1 pick time = 4 runs, each equal to its single run --------
cat > "$tmp/sweep.textproto" << EOF2
name: "t"
scenario: "$scen/payload-normalized.textproto"
scenario: "$scen/payload-fixed_pid-w10.textproto"
payload_kg: [4, 12]
pick_time_s: [1.5]
EOF2
"$bin" sweep "$tmp/sweep.textproto" --out "$tmp/sw" --workers 2 > "$tmp/sweep.out" 2>&1 || fail "sweep: $(cat "$tmp/sweep.out")"
[[ $(($(wc -l < "$tmp/sw/sweep.csv") - 1)) -eq 4 ]] || fail "sweep.csv rows"
for s in payload-normalized payload-fixed_pid-w10; do
  for m in 4 12; do
    sed -e "s/events { t_s: 2.0 payload { mass_kg: 8 } }/events { t_s: 1.5 payload { mass_kg: $m } }/" \
      "$scen/$s.textproto" > "$tmp/$s-$m.textproto"
    grep -q "t_s: 1.5 payload { mass_kg: $m }" "$tmp/$s-$m.textproto" || fail "could not make the single run"
    # Another payload than the scenario's: its expectations may be missed (exit 1); the metrics
    # are what is compared.
    rc=0
    "$bin" run --mode inprocess "$tmp/$s-$m.textproto" --out "$tmp/single-$s-$m" \
      --no-figures > /dev/null || rc=$?
    [[ $rc -le 1 ]] || fail "$s, $m kg: exit $rc"
    "$py" - "$tmp/sw/sweep.csv" "$tmp/single-$s-$m/summary.json" "$s" "$m" << 'PY' || fail "$s, $m kg: sweep != single run"
import csv, json, sys
rows = [r for r in csv.DictReader(open(sys.argv[1]))
        if r["scenario"] == sys.argv[3] and float(r["payload_kg"]) == float(sys.argv[4])]
assert len(rows) == 1, rows
single = json.load(open(sys.argv[2]))["joints"]
for j, m in enumerate(single, start=1):
    assert float(rows[0][f"rms{j}"]) == m["rms_error"], (j, rows[0][f"rms{j}"], m["rms_error"])
    assert float(rows[0][f"torque_tv{j}"]) == m["torque_total_variation"]
PY
  done
done
printf 'name: "bad"\nscenario: []\n' > "$tmp/bad.textproto"
rc=0
"$bin" sweep "$tmp/bad.textproto" > /dev/null 2> "$tmp/err.txt" || rc=$?
[[ $rc -eq 2 ]] || fail "bad sweep file: exit $rc"
# --- verdicts in diff, and an unwritable --out refused before the run ---------------------------
grep -q "^verdict .* ok .* ok" "$tmp/diff.txt" || fail "diff shows no verdicts: $(grep verdict "$tmp/diff.txt")"
for mode in inprocess lockstep; do
  rc=0
  start=$SECONDS
  "$bin" run --mode $mode "$scen/payload.textproto" --out /dev/null/run --no-figures \
    > /dev/null 2> "$tmp/err.txt" || rc=$?
  [[ $rc -eq 2 ]] || fail "$mode, --out under a file: exit $rc, expected 2"
  grep -q "^armloop run: --out: /dev/null/run: cannot create the run directory" "$tmp/err.txt" \
    || fail "$mode, --out: $(cat "$tmp/err.txt")"
  (( SECONDS - start <= 2 )) || fail "$mode: refused only after $((SECONDS - start)) s"
done
# --- gains: the scenario's sample period, unless the flag replaces it; exit 0 stable, 1 not ----
sed 's/^gain_check .*//' "$scen/arm3-payload-fixed_pid.textproto" > "$tmp/gains.textproto"
echo 'gain_check { sample_period_s: 0.7 }' >> "$tmp/gains.textproto"
"$bin" gains "$tmp/gains.textproto" > "$tmp/gains.txt" || fail "gains: exit $?"
grep -q "the reference every 0.7 s" "$tmp/gains.txt" || fail "gains: $(head -1 "$tmp/gains.txt")"
"$bin" gains "$tmp/gains.textproto" --sample-period-s 0.2 > "$tmp/gains.txt" || fail "gains: exit $?"
grep -q "the reference every 0.2 s" "$tmp/gains.txt" || fail "gains --sample-period-s: $(head -1 "$tmp/gains.txt")"
rc=0
"$bin" gains "$scen/arm6-payload-fixed_pid.textproto" > "$tmp/gains.txt" || rc=$?
[[ $rc -eq 1 ]] || fail "gains of the direct-drive 6-link arm: exit $rc, expected 1 (unstable)"
echo "tools: diff, sweep, gains and --out checks passed"
