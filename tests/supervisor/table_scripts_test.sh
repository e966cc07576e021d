#!/usr/bin/env bash
# Checks supervisor/ablation_table.py and supervisor/reproduction_table.py on two real runs
# (payload with the normalized neuro-PID and with fixed_pid ω = 10): the cells carry the
# summaries' numbers, and a missing run directory exits 2 naming it.
# Usage: table_scripts_test.sh ARMLOOP_BINARY SOURCE_ROOT
set -euo pipefail
bin=$1
src=$2
py=/usr/bin/python3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() {
  echo "table_scripts: FAIL: $*" >&2
  exit 1
}

"$bin" run --mode inprocess "$src/supervisor/scenarios/payload-normalized.textproto" --out "$tmp/n" --no-figures > /dev/null
"$bin" run --mode inprocess "$src/supervisor/scenarios/payload-fixed_pid-w10.textproto" --out "$tmp/f" --no-figures > /dev/null

# The expected cells, computed here from summary.json independently of the scripts' code.
expect=$("$py" - "$tmp/n" "$tmp/f" <<'PY'
import json, sys
n = json.load(open(sys.argv[1] + "/summary.json"))["joints"]
f = json.load(open(sys.argv[2] + "/summary.json"))["joints"]
print(" | ".join("%.3f" % (1e3 * j["rms_error"]) for j in n))
print(" | ".join("%+.1f %%" % (100 * (a["rms_error"] / b["rms_error"] - 1)) for a, b in zip(n, f)))
print(" / ".join("%.3f" % (1e3 * j["rms_error"]) for j in n))
PY
)
ablation=$("$py" "$src/supervisor/ablation_table.py" "$tmp/f" "learned=$tmp/n" "α = 2=$tmp/n")
[[ $(wc -l <<< "$ablation") -eq 4 ]] || fail "ablation table: expected header, rule and 2 rows: $ablation"
grep -qF "| learned | $(sed -n 1p <<< "$expect") | $(sed -n 2p <<< "$expect") |" <<< "$ablation" \
  || fail "ablation table: RMS cells do not match the summaries: $ablation"
grep -qF "| α = 2 |" <<< "$ablation" || fail "ablation table: a label with '=' was split"
repro=$("$py" "$src/supervisor/reproduction_table.py" "$tmp/n" "$tmp/f")
grep -qF "| payload-normalized | neuro_pid/normalized | $(sed -n 3p <<< "$expect") |" <<< "$repro" \
  || fail "reproduction table: RMS cells do not match: $repro"

for script in ablation_table.py reproduction_table.py; do
  rc=0
  "$py" "$src/supervisor/$script" "$tmp/f" "x=$tmp/missing" > /dev/null 2> "$tmp/err.txt" || rc=$?
  [[ $rc -eq 2 ]] || fail "$script on a missing run: exit $rc, expected 2"
  grep -q "$tmp/missing/summary.json" "$tmp/err.txt" || fail "$script: message does not name the file"
done
echo "table_scripts: all checks passed"
