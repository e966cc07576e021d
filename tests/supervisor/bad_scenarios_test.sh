#!/usr/bin/env bash
# Every malformed scenario file of tests/supervisor/data/bad_scenarios is rejected before anything
# starts: exit code 2, one message naming the file and line (the offending field's where the file
# has it, else its enclosing message's, line 1 at the top level) and the field or reason, by
# `armloop run --mode inprocess`, by the distributed launcher `armloop run` and by
# `armloop-supervisor`. The first line of each file says what to
# expect: "# expect: :LINE:|TEXT".
#   bad_scenarios_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1
src=$2
dir="$src/tests/supervisor/data/bad_scenarios"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
n=0
for f in "$dir"/*.textproto; do
  expect=$(head -1 "$f" | sed 's/^# expect: //')
  where=${expect%%|*}
  what=${expect#*|}
  # Every message carries a line: a field the file leaves out is named at its enclosing message's.
  [[ $where == :*: ]] || { echo "FAIL $(basename "$f"): its expect line names no line" >&2; exit 1; }
  for cmd in "run --mode inprocess" "run --mode lockstep" supervisor; do
    if [[ $cmd == supervisor ]]; then
      argv=("$build/supervisor/armloop-supervisor" "$f" --out "$tmp/out" --domain 231)
    else
      read -ra mode <<< "$cmd"
      argv=("$build/supervisor/armloop" "${mode[@]}" "$f" --out "$tmp/out" --domain 231)
    fi
    rc=0
    "${argv[@]}" > "$tmp/stdout" 2> "$tmp/stderr" || rc=$?
    msg=$(cat "$tmp/stderr")
    [[ $rc -eq 2 ]] || { echo "FAIL $(basename "$f") ($cmd): exit $rc: $msg" >&2; exit 1; }
    grep -qF -- "$f$where" "$tmp/stderr" || { echo "FAIL $(basename "$f") ($cmd): no '$f$where' in: $msg" >&2; exit 1; }
    grep -qF -- "$what" "$tmp/stderr" || { echo "FAIL $(basename "$f") ($cmd): no '$what' in: $msg" >&2; exit 1; }
    [[ ! -e $tmp/out ]] || { echo "FAIL $(basename "$f") ($cmd): a run directory was written" >&2; exit 1; }
  done
  n=$((n + 1))
done
[[ $n -ge 30 ]] || { echo "FAIL: only $n bad scenario files" >&2; exit 1; }
echo "bad_scenarios: $n files x 3 commands: each exit 2 with file:line and the reason, nothing started"
