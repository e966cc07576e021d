#!/usr/bin/env bash
# A second DDS vendor against the bench (docs/interfaces.md, "Other vendors"): Cyclone DDS
# programs of the test's own (tests/interop/cyclone_peer.c: Cyclone's C API, types from
# idl/armloop.idl by idlc) on every topic of a lockstep run.
#
#   interop_test.sh BUILD SRC CASE DOMAIN
#   cyclone   a Cyclone reader on every topic: every sample it got equals what the run recorded
#             (compare_cyclone.py: step, q and torque per joint, diagnostics, event kinds, the
#             scenario's text, statuses, checkpoints, statistics); a Cyclone command writer for
#             joint 2 meanwhile: its commands are refused and counted, the record is the
#             in-process one, and the verdict (degraded) names its writer's GUID
#   stall     a Cyclone peer whose readers never take (room for 1 sample each) and one stopped with
#             SIGSTOP, on every topic of a lockstep run: the record is the in-process one, nothing
#             lost, verdict ok (no reader can stall the loop)
set -euo pipefail
build=$1
src=$2
case_name=$3
shift 3
suite=interop
source "$src/tests/supervisor/lib.sh"
peer="$build/tests/interop/cyclone_peer"
compare="$src/tests/interop/compare_cyclone.py"


case $case_name in
  cyclone)
    domain=$1
    scenario="$src/tests/supervisor/data/long-40s.textproto"
    "$armloop" run --mode inprocess --no-sensitivity-probe "$scenario" --out "$tmp/ref" --no-figures > /dev/null
    mkdir -p "$tmp/peer"
    "$peer" read "$tmp/peer" 120 "$domain" > "$tmp/reader.out" 2>&1 &
    reader=$!
    started+=("$reader")
    "$peer" write 2 2000 120 "$domain" > "$tmp/writer.out" 2>&1 &
    writer=$!
    started+=("$writer")
    sleep 1  # both discovered by the bench's processes as they start
    rc=0
    "$armloop" run --mode lockstep --domain "$domain" "$scenario" --out "$tmp/run" --no-figures \
      > "$tmp/run.out" 2>&1 || rc=$?
    wait "$reader" || fail "the Cyclone reader failed: $(tail -3 "$tmp/reader.out")"
    wait "$writer" || fail "the Cyclone writer failed: $(tail -3 "$tmp/writer.out")"
    guid=$(sed -n 's/^guid //p' "$tmp/writer.out")
    written=$(sed -n 's/^written //p' "$tmp/writer.out")
    [[ -n $guid && ${written:-0} -gt 0 ]] || fail "the Cyclone writer wrote nothing: $(cat "$tmp/writer.out")"
    log "Cyclone reader: $(tr '\n' ';' < "$tmp/reader.out")"
    "$py" "$compare" "$tmp/peer" "$tmp/run" "$scenario" > "$tmp/table.txt" 2> "$tmp/compare.err" \
      || fail "what Cyclone read differs from the record: $(head -5 "$tmp/compare.err")"
    cat "$tmp/table.txt"
    # The Cyclone writer owns nothing: the record is the in-process one ...
    [[ $rc -eq 1 ]] || fail "the run beside a Cyclone command writer: exit $rc, expected 1 (degraded)"
    same_record "$tmp/ref" "$tmp/run"
    # ... its commands were refused and counted, and the verdict names it.
    n=$(writer_commands "$tmp/run/summary.json" 2 "$guid")
    [[ $n -gt 0 ]] || fail "the verdict does not name the Cyclone writer $guid: $(summary "$tmp/run/summary.json" "d['verdict']['problems']")"
    refused=$(summary "$tmp/run/summary.json" "d['rejected']['foreign_writer'] + d['rejected']['stale']")
    [[ $refused -ge $n ]] || fail "the plant refused $refused commands; the supervisor saw $n from Cyclone"
    log "Cyclone writer $guid: $written written, $n seen by the supervisor, $refused refused by the plant, none applied"
    ;;
  stall)
    # issue 18: one Cyclone reader that matched and never acknowledged (joint_command, keep all
    # with room for 1 sample) stalled controller 1 at step 3 527, joint 1 was lost and the record
    # differed from in-process. Two misbehaving peers on every topic: one whose readers never take
    # and have room for 1 sample each, one stopped with SIGSTOP once matched (it neither takes nor
    # acknowledges, and its participant stays alive to Fast DDS for its lease, 10 s). The loop
    # must not care: the record is the in-process one, nothing lost, no joint lost (verdict ok).
    # (How much the extra readers cost in steps/s is a measurement: scripts/bench-interop.)
    domain=$1
    scenario="$src/tests/supervisor/data/long-40s.textproto"
    "$armloop" run --mode inprocess --no-sensitivity-probe "$scenario" --out "$tmp/ref" --no-figures > /dev/null
    "$peer" stall never_take 120 "$domain" > "$tmp/never_take.out" 2>&1 &
    started+=("$!")
    "$peer" stall plain 120 "$domain" > "$tmp/stopped.out" 2>&1 &
    stopped=$!
    started+=("$stopped")
    rc=0
    "$armloop" run --mode lockstep --domain "$domain" "$scenario" --out "$tmp/run" --no-figures \
      > "$tmp/run.out" 2>&1 &
    run=$!
    started+=("$run")
    for _ in $(seq 300); do
      grep -q "^matched" "$tmp/stopped.out" && break
      sleep 0.05
    done
    grep -q "^matched" "$tmp/stopped.out" || fail "the peer to stop never matched every topic"
    kill -STOP "$stopped"
    wait "$run" || rc=$?
    kill -CONT "$stopped" 2> /dev/null || true
    [[ $rc -eq 0 ]] || fail "the run beside misbehaving readers: exit $rc (verdict $(summary "$tmp/run/summary.json" "d['verdict']['status']"))"
    same_record "$tmp/ref" "$tmp/run"
    lost=$(summary "$tmp/run/summary.json" "d['samples_lost']")
    [[ $lost -eq 0 ]] || fail "$lost samples lost"
    grep -q "^matched" "$tmp/never_take.out" || fail "the never-taking peer did not match every topic"
    log "beside a never-taking and a stopped reader on every topic: record identical, verdict ok, $(summary "$tmp/run/summary.json" "round(d['timing']['steps_per_second'])") steps/s"
    ;;
  *)
    fail "unknown case $case_name"
    ;;
esac
