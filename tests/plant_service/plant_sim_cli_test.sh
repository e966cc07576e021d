#!/usr/bin/env bash
# armloop-plant-sim as a user runs it: replay a torque file, check the output; bad input -> exit 2
# with the line number.
set -euo pipefail
sim=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

# 1. Gravity compensation torques hold the arm still: at q = (0, 0) (horizontal),
#    G1 = (m1+m2) g l1 + m2 g l2 = 18*9.81*0.5 + 8*9.81*0.5 = 127.53, G2 = 8*9.81*0.5 = 39.24.
{ echo "t,tau1,tau2"; for k in $(seq 0 99); do printf '%s,127.53,39.24\n' "$(awk "BEGIN{print $k*0.002}")"; done; } > "$tmp/hold.csv"
"$sim" --q1 0 --q2 0 < "$tmp/hold.csv" > "$tmp/hold.out"
[ "$(head -1 "$tmp/hold.out")" = "t,q1,q2,q1dot,q2dot" ] || fail "header: $(head -1 "$tmp/hold.out")"
[ "$(wc -l < "$tmp/hold.out")" -eq 102 ] || fail "expected header + 101 rows, got $(wc -l < "$tmp/hold.out")"
awk -F, 'NR>1 { for (i=2;i<=5;i++) if ($i > 1e-9 || $i < -1e-9) { print "moved: " $0; exit 1 } }' "$tmp/hold.out" \
  || fail "the arm moved under gravity compensation"
tail -1 "$tmp/hold.out" | awk -F, '{ exit !($1 > 0.2 - 1e-12 && $1 < 0.2 + 1e-12) }' || fail "last time is not 0.2: $(tail -1 "$tmp/hold.out")"

# 2. Zero torque: the arm falls (q1 decreases from horizontal), deterministic output.
{ for k in $(seq 0 49); do printf '%s,0,0\n' "$(awk "BEGIN{print $k*0.002}")"; done; } > "$tmp/zero.csv"
"$sim" < "$tmp/zero.csv" > "$tmp/a.out"
"$sim" < "$tmp/zero.csv" > "$tmp/b.out"
cmp -s "$tmp/a.out" "$tmp/b.out" || fail "two replays differ"
awk -F, 'END { if ($2 >= 0) exit 1 }' "$tmp/a.out" || fail "the arm did not fall"

# 3. A payload makes it fall differently; --m2 changes the arm.
"$sim" --payload 0.05:8 < "$tmp/zero.csv" > "$tmp/p.out"
cmp -s "$tmp/a.out" "$tmp/p.out" && fail "payload change had no effect"
head -27 "$tmp/a.out" | cmp -s - <(head -27 "$tmp/p.out") || fail "payload changed rows before t = 0.05"

# 4. Three links via --link, --q list.
printf '0,0,0,0\n0.002,0,0,0\n' | "$sim" --link 0.4:3 --link 0.3:2 --link 0.2:1 --q 0.1,0.2,0.3 > "$tmp/three.out"
[ "$(head -1 "$tmp/three.out")" = "t,q1,q2,q3,q1dot,q2dot,q3dot" ] || fail "3-link header"
sed -n 2p "$tmp/three.out" | grep -q '^0,0.10000000000000001,0.20000000000000001,0.29999999999999999,0,0,0$' \
  || fail "3-link initial row: $(sed -n 2p "$tmp/three.out")"

# 5. Bad input: exit code 2 and the line number.
expect_usage() {  # expect_usage "<stdin>" "<message part>" args...
  local input=$1 part=$2; shift 2
  set +e; printf '%b' "$input" | "$sim" "$@" > /dev/null 2> "$tmp/err"; local rc=$?; set -e
  [ $rc -eq 2 ] || fail "expected exit 2 for '$*' / '$input', got $rc: $(cat "$tmp/err")"
  grep -q -- "$part" "$tmp/err" || fail "message for '$*' lacks '$part': $(cat "$tmp/err")"
}
expect_usage 't,tau1,tau2\n0,1,2\n0.002,oops,2\n' 'stdin:3: field tau1'
expect_usage '0,1,2\n0.002,1\n' 'stdin:2: expected 3 fields'
expect_usage '0,1,2\n0.004,1,2\n' 'stdin:2: time'
expect_usage '0,1,2\n' '--link' --link 0.5
expect_usage '0,1,2\n' 'link_masses\[2\]' --m2 -3
expect_usage '0,1,2\n' '--q: expected 2' --q 1,2,3
expect_usage '0,1,2\n' 'Run with --help' --bogus
expect_usage '0,1,2\n' 'mass must be' --payload 1:-4

# 6. --help and --version exit 0.
"$sim" --help | grep -q -- '--payload' || fail "--help lacks --payload"
"$sim" --version | grep -qE '^[0-9]+\.[0-9]+\.[0-9]+' || fail "--version"
echo "plant_sim_cli: all checks passed"
