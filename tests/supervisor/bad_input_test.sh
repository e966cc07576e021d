#!/usr/bin/env bash
# Hostile input files and bad flags (issue 17, item 6), made in the test's own scratch folder:
# each is refused with exit 2 and a message naming the file (and line) or the flag, within the
# test's time bound (a FIFO once hung a start, /dev/zero was read for 25 s and 2 GiB, a weight
# file naming /dev/zero crashed after 32 s), with no run directory written and — where strace may
# trace — no process started (the command's own execve is the only one).
#   bad_input_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1
src=$2
armloop="$build/supervisor/armloop"
supervisor="$build/supervisor/armloop-supervisor"
scen="$src/supervisor/scenarios"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "bad_input: FAIL: $*" >&2; exit 1; }

# strace may be missing or refused (no ptrace in some containers): then "nothing started" rests
# on the exit code, the message and the absent run directory alone.
trace=()
if command -v strace > /dev/null && strace -f -qq -e trace=execve -o /dev/null true 2> /dev/null; then
  trace=(strace -f -qq -e trace=execve -o "$tmp/execve")
else
  echo "bad_input: strace cannot trace here: processes started are not counted"
fi

n=0
# refused NAME TEXT COMMAND...: exit 2 within 20 s, TEXT on stderr, no run directory, one execve.
refused() {
  local name=$1 text=$2
  shift 2
  rm -rf "$tmp/out" "$tmp/execve"
  local rc=0
  timeout 20 "${trace[@]}" "$@" > "$tmp/stdout" 2> "$tmp/stderr" || rc=$?
  local msg
  msg=$(grep -v '^\s*$' "$tmp/stderr" | tail -n 3)
  [[ $rc -eq 2 ]] || fail "$name: exit $rc (2 expected; 124: the 20 s bound): $msg"
  grep -qF -- "$text" "$tmp/stderr" || fail "$name: no '$text' in: $msg"
  [[ ! -e $tmp/out ]] || fail "$name: a run directory was written"
  if [[ ${#trace[@]} -gt 0 ]]; then
    local execs
    execs=$(grep -c 'execve(.*= 0$' "$tmp/execve" || true)
    [[ $execs -eq 1 ]] || fail "$name: $((execs - 1)) processes started: $(grep 'execve(' "$tmp/execve" | tail -n 4)"
  fi
  n=$((n + 1))
}
# every_command NAME TEXT SCENARIO [FLAGS...]: the in-process run, the launcher (lockstep) and
# armloop-supervisor.
every_command() {
  local name=$1 text=$2 scenario=$3
  shift 3
  refused "$name (run --mode inprocess)" "$text" "$armloop" run "$scenario" --mode inprocess \
    --out "$tmp/out" --no-figures "$@"
  refused "$name (run --mode lockstep)" "$text" "$armloop" run "$scenario" --mode lockstep \
    --out "$tmp/out" --domain 232 --no-figures "$@"
  refused "$name (armloop-supervisor)" "$text" "$supervisor" "$scenario" --out "$tmp/out" \
    --domain 232 --no-figures "$@"
}

# The hostile files: a FIFO nobody writes, a symlink to /dev/zero, a sparse file of 3 GiB.
mkfifo "$tmp/fifo.textproto"
ln -s /dev/zero "$tmp/zero.textproto"
truncate -s 3G "$tmp/huge.textproto"

# The scenario file itself.
every_command "scenario: FIFO" "$tmp/fifo.textproto: a FIFO, not a regular file" "$tmp/fifo.textproto"
every_command "scenario: /dev/zero" "$tmp/zero.textproto: a character device, not a regular file" \
  "$tmp/zero.textproto"
every_command "scenario: 3 GiB" "$tmp/huge.textproto: 3221225472 bytes, more than the 1 MiB" \
  "$tmp/huge.textproto"

# A weight checkpoint the scenario loads: named at the scenario's line of load_weights.
for kind in fifo zero huge; do
  printf 'name: "bad"\nduration_s: 1\ncontroller { joint: 0 neuro_pid { variant: "paper"\n  load_weights: "%s.textproto" } }\n' \
    "$kind" > "$tmp/weights-$kind.textproto"
done
at="$tmp/weights-fifo.textproto:4: controller[0].neuro_pid.load_weights: $tmp/fifo.textproto"
every_command "load_weights: FIFO" "$at: a FIFO, not a regular file" "$tmp/weights-fifo.textproto"
at="$tmp/weights-zero.textproto:4: controller[0].neuro_pid.load_weights: $tmp/zero.textproto"
every_command "load_weights: /dev/zero" "$at: a character device" "$tmp/weights-zero.textproto"
at="$tmp/weights-huge.textproto:4: controller[0].neuro_pid.load_weights: $tmp/huge.textproto"
every_command "load_weights: 3 GiB" "$at: 3221225472 bytes, more than the 1 MiB" \
  "$tmp/weights-huge.textproto"

# --seed: an unsigned decimal (-1 once ran as 2^64 - 1).
for seed in -1 18446744073709551616 1e3; do
  every_command "--seed $seed" "--seed: must be an integer in 0..18446744073709551615, got '$seed'" \
    "$scen/nominal.textproto" --seed "$seed"
done

# --profile: checked whole (file, XML, the 'armloop' participant profile) before any process
# starts, in both distributed modes and by the supervisor.
echo '<garbage' > "$tmp/bad.xml"
sed 's/profile_name="armloop"/profile_name="other"/' "$src/config/dds/udp.xml" > "$tmp/other.xml"
grep -q 'profile_name="other"' "$tmp/other.xml" || fail "udp.xml has no participant profile named armloop"
profiles=("$tmp/bad.xml|--profile $tmp/bad.xml: not a valid Fast DDS XML profile file"
          "$tmp/other.xml|--profile $tmp/other.xml: has no participant profile named 'armloop'"
          "$tmp/fifo.textproto|--profile $tmp/fifo.textproto: a FIFO, not a regular file"
          "/dev/zero|--profile /dev/zero: a character device, not a regular file"
          "$tmp/huge.textproto|--profile $tmp/huge.textproto: 3221225472 bytes, more than the 1 MiB"
          "nosuch|--profile nosuch: unknown profile")
for entry in "${profiles[@]}"; do
  profile=${entry%%|*}
  text=${entry#*|}
  for mode in lockstep freerun; do
    refused "--profile $profile (run --mode $mode)" "$text" "$armloop" run "$scen/nominal.textproto" \
      --mode "$mode" --out "$tmp/out" --domain 232 --no-figures --profile "$profile"
  done
  refused "--profile $profile (armloop-supervisor)" "$text" "$supervisor" "$scen/nominal.textproto" \
    --out "$tmp/out" --domain 232 --no-figures --profile "$profile"
done

echo "bad_input: $n refusals: each exit 2 naming the file or flag, none started a process"
