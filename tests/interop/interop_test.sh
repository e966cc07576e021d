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
#   stall     a Cyclone peer whose readers never take (keep all), and one stopped
#             with SIGSTOP, each on every topic of a lockstep run: the record is the in-process
#             one, nothing lost, verdict ok, steps/s against clean runs alternated with them (no
#             reader can stall the loop)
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
    "$armloop" run --mode inprocess "$scenario" --out "$tmp/ref" --no-figures > /dev/null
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
    # differed from in-process. Two misbehaving peers, each on every topic of its own run: one
    # whose readers never take (keep all: their histories grow), one stopped with SIGSTOP once
    # matched (it neither takes nor acknowledges, and its participant stays alive to Fast DDS for
    # its lease, 10 s). The loop must not care: the record is the in-process one, nothing lost, no
    # joint lost (verdict ok). (Both peers at once do not make a test of armloop: the stopped
    # Cyclone participant stalls the other one's own discovery, which then matches nothing.)
    # Clean and misbehaved runs alternate, twice each; their steps/s are reported, and must stay
    # above half the clean runs' (the stall this replaced ran at 0.46; what the bench costs
    # beside such a reader is a figure: scripts/bench-interop, docs/interfaces.md).
    domain=$1
    scenario="$src/tests/supervisor/data/long-40s.textproto"
    "$armloop" run --mode inprocess "$scenario" --out "$tmp/ref" --no-figures > /dev/null
    steps_per_s() { summary "$1/summary.json" "round(d['timing']['steps_per_second'])"; }
    stop_peer() {  # SIGTERM: the peer prints what it matched and ends; SIGKILL after 5 s
      kill -CONT "$1" 2> /dev/null || true
      kill -TERM "$1" 2> /dev/null || true
      for _ in $(seq 50); do kill -0 "$1" 2> /dev/null || break; sleep 0.1; done
      kill -KILL "$1" 2> /dev/null || true
      wait "$1" 2> /dev/null || true
    }
    declare -A sum=([clean]=0 [never_take]=0 [stopped]=0)
    for round in 1 2; do
      for case_ in clean never_take stopped; do
        run="$tmp/$case_$round"
        peer_pid=""
        if [[ $case_ != clean ]]; then
          mode=never_take
          [[ $case_ == stopped ]] && mode=plain
          "$peer" stall "$mode" 120 "$domain" > "$run.peer" 2>&1 &
          peer_pid=$!
          started+=("$peer_pid")
        fi
        rc=0
        "$armloop" run --mode lockstep --domain "$domain" "$scenario" --out "$run" --no-figures \
          > "$run.out" 2>&1 &
        runner=$!
        started+=("$runner")
        if [[ $case_ != clean ]]; then
          for _ in $(seq 300); do
            grep -q "^matched" "$run.peer" && break
            sleep 0.05
          done
          grep -q "^matched" "$run.peer" || fail "$case_ (round $round): the peer never matched every topic at once"
          [[ $case_ == stopped ]] && kill -STOP "$peer_pid"
        fi
        wait "$runner" || rc=$?
        # Ended now, not left to their 120 s: the next run's processes must not meet them.
        [[ -n $peer_pid ]] && stop_peer "$peer_pid"
        [[ $rc -eq 0 ]] || fail "$case_ (round $round): exit $rc (verdict $(summary "$run/summary.json" "d['verdict']['status']"))"
        same_record "$tmp/ref" "$run"
        lost=$(summary "$run/summary.json" "d['samples_lost']")
        [[ $lost -eq 0 ]] || fail "$case_ (round $round): $lost samples lost"
        sum[$case_]=$((sum[$case_] + $(steps_per_s "$run")))
      done
    done
    for case_ in never_take stopped; do
      ratio=$("$py" -c "import sys; print('%.2f' % (int(sys.argv[1]) / int(sys.argv[2])))" "${sum[$case_]}" "${sum[clean]}")
      log "beside a $case_ reader on every topic: records identical, verdict ok, $((sum[$case_] / 2)) steps/s against $((sum[clean] / 2)) clean (ratio $ratio)"
      "$py" -c "import sys; sys.exit(0 if int(sys.argv[1]) >= 0.5 * int(sys.argv[2]) else 1)" "${sum[$case_]}" "${sum[clean]}" \
        || fail "lockstep beside a $case_ reader ran at $ratio of a clean run's steps/s (the stall it replaced: 0.46)"
    done
    ;;
  *)
    fail "unknown case $case_name"
    ;;
esac
