#!/usr/bin/env bash
# The distributed run as real processes on loopback (docs/architecture.md, the sync contract).
# Each case uses its own DDS domain id, so cases can run in parallel.
#   distributed_test.sh BUILD_DIR SOURCE_DIR CASE [ARGS]
# Cases:
#   identity DOMAIN SCENARIO...  lockstep records (and weight checkpoints) bit-identical to the
#                                default in-process run (`armloop diff` says so); only in-process
#                                writes sensitivity.csv
#   freerun DOMAIN               a 5 s free run completes and reports its loop statistics
#   missing_controller DOMAIN [SCENARIO JOINT]  the controller of JOINT never starts: the
#                                supervisor fails within a bounded time, naming it and only it
#   two_domains DOMAIN_A DOMAIN_B  two runs at once on different domains do not interfere
#   sigint DOMAIN                Ctrl-C to the launcher stops every child: no orphan, no
#                                shared-memory segment left behind
#   cli                          --help, --version and bad flags or files of every binary
#   monitor DOMAIN               armloop top --once and armloop echo against a running (lockstep)
#                                bench
#   diverged DOMAIN              a 6-link arm whose gains are too stiff (ω = 10): in-process and
#                                lockstep stop at the same state out of bounds with the same record,
#                                free-run stops too; every mode exits 3 with verdict diverged,
#                                naming joint, step and value
#   outside_first DOMAIN         an outside participant (tests/outside) up before a lockstep run
#                                answers joint 1's states first: it never owns the joint (the
#                                record is the in-process one), the verdict is degraded and names
#                                its writer's GUID with the count of its commands
#   impostor_plant DOMAIN        an outside participant (tests/outside --as plant-impostor) with a
#                                JointState writer and a command reader on joint 1's partition,
#                                and no plant: controller 1 does not say READY (it waits for the
#                                plant's participant, not for a count of matches); with the plant
#                                started the run completes, its record the in-process one
#   adversarial DOMAIN           10^4 bad commands from a separate participant during a lockstep
#                                run: 0 applied (the record is the in-process one), 0 crashes,
#                                each counted under its reason
set -euo pipefail
build=$1
src=$2
case_name=$3
shift 3
suite=distributed
source "$src/tests/supervisor/lib.sh"


case $case_name in
  diverged)
    domain=$1
    # The shipped 6-link fixed PID, its triple pole at ω = 10 instead of 5: unstable at dt = 2 ms
    # on this arm (docs/method.md, "Longer arms").
    sed -e 's/omega_rad_s: 5/omega_rad_s: 10/' "$scen/arm6-payload-fixed_pid.textproto" \
      > "$tmp/arm6-w10.textproto"
    for mode in inprocess lockstep freerun; do
      rc=0
      "$armloop" run --mode $mode --domain "$domain" "$tmp/arm6-w10.textproto" \
        --out "$tmp/$mode" --no-figures > "$tmp/$mode.out" 2>&1 || rc=$?
      [[ $rc == 3 ]] || fail "$mode: exit $rc, expected 3 (diverged)"
      j="$tmp/$mode/summary.json"
      [[ $(summary "$j" "d['verdict']['status']") == diverged ]] || fail "$mode: verdict"
      [[ $(summary "$j" "d['verdict']['exit_code']") == 3 ]] || fail "$mode: exit_code"
      step=$(summary "$j" "d['verdict']['divergence']['step']")
      [[ $(summary "$j" "d['steps_recorded']") == "$step" ]] || fail "$mode: record not cut at $step"
      problem=$(summary "$j" "d['verdict']['problems'][0]")
      [[ $problem == "diverged: joint "*" at step $step: "*" (bound "* ]] || fail "$mode: '$problem'"
      grep -q "verdict: diverged (exit 3)" "$tmp/$mode.out" || fail "$mode: no verdict printed"
      log "$mode: exit 3, $problem"
    done
    # Lockstep stops where in-process does, with the same record.
    [[ $(summary "$tmp/lockstep/summary.json" "d['verdict']['divergence']") == \
       $(summary "$tmp/inprocess/summary.json" "d['verdict']['divergence']") ]] \
      || fail "lockstep diverged elsewhere than in-process"
    same_record "$tmp/inprocess" "$tmp/lockstep"
    ;;
  identity)
    domain=$1
    shift
    for s in "$@"; do
      "$armloop" run --mode inprocess "$scen/$s.textproto" \
        --out "$tmp/$s-inprocess" --no-figures > /dev/null
      "$armloop" run --mode lockstep --domain "$domain" "$scen/$s.textproto" \
        --out "$tmp/$s-lockstep" --no-figures > "$tmp/$s.out" 2>&1 \
        || fail "$s: lockstep run failed"
      same_record "$tmp/$s-inprocess" "$tmp/$s-lockstep"
      # The README's check, on the default in-process run: the analysis probe is in-process
      # sensitivity.csv, not a record.csv column that would differ (issue 21).
      "$armloop" diff "$tmp/$s-inprocess" "$tmp/$s-lockstep" > "$tmp/$s.diff" \
        || fail "$s: armloop diff: $(cat "$tmp/$s.diff")"
      [[ -s $tmp/$s-inprocess/sensitivity.csv ]] || fail "$s: in-process wrote no sensitivity.csv"
      [[ ! -e $tmp/$s-lockstep/sensitivity.csv ]] || fail "$s: lockstep wrote a sensitivity.csv"
      "$py" - "$tmp/$s-inprocess/sensitivity.csv" "$tmp/$s-inprocess/record.csv" << 'PY' \
        || fail "$s: sensitivity.csv"
import csv, math, sys
probe = list(csv.reader(open(sys.argv[1])))
rows = sum(1 for _ in open(sys.argv[2]))
assert len(probe) == rows, (len(probe), rows)
assert probe[0][0] == "t" and probe[0][1] == "sens_true1", probe[0]
assert all(math.isfinite(float(v)) and float(v) > 0 for r in probe[1:] for v in r[1:])
PY
      [[ $(summary "$tmp/$s-lockstep/summary.json" "d['complete']") == True ]] || fail "$s: incomplete"
      [[ $(summary "$tmp/$s-lockstep/summary.json" "d['mode']") == lockstep ]] || fail "$s: mode"
      log "$s: lockstep record identical to in-process ($(wc -l < "$tmp/$s-lockstep/record.csv") lines)"
    done
    ;;
  freerun)
    domain=$1
    rc=0
    "$armloop" run --mode freerun --domain "$domain" "$src/tests/supervisor/data/freerun-5s.textproto" \
      --out "$tmp/fr" --no-figures > "$tmp/fr.out" 2>&1 || rc=$?
    j="$tmp/fr/summary.json"
    rc=$(brief_losses_only "$j" "$rc")
    [[ $rc -eq 0 ]] || fail "freerun failed (exit $rc): $(summary "$j" "d['verdict']['problems']")"
    [[ $(summary "$j" "d['steps_recorded']") == 2500 ]] || fail "steps_recorded"
    [[ $(summary "$j" "d['complete']") == True ]] || fail "incomplete: $(summary "$j" "d['samples_lost']") lost"
    for key in p50 p99 max; do
      [[ $(summary "$j" "d['timing']['latency_us']['$key'] > 0") == True ]] || fail "latency $key missing"
    done
    # The absolute-time loop holds the mean period on dt = 2 ms (jitter moves single periods only).
    [[ $(summary "$j" "abs(d['timing']['period_us']['mean'] - 2000) < 100") == True ]] \
      || fail "mean period $(summary "$j" "d['timing']['period_us']['mean']") us"
    [[ $(summary "$j" "'missed_deadlines' in d['timing']") == True ]] || fail "missed_deadlines missing"
    [[ $(summary "$j" "len(d['timing']['processes'])") == 3 ]] || fail "processes"
    log "$(grep '^loop:' "$tmp/fr.out")"
    ;;
  missing_controller)
    domain=$1
    scenario=${2:-payload}
    missing=${3:-2}
    joints=$(grep -c "links {" "$scen/$scenario.textproto" || true)
    [[ $joints -gt 0 ]] || joints=2
    common=(--domain "$domain")
    # Ready timeouts of 10 s: starting 8 processes at once on a loaded 2-core machine can take
    # seconds, and only the missing controller may be named.
    "$supervisor" "$scen/$scenario.textproto" --out "$tmp/run" --no-figures --ready-timeout-s 10 \
      "${common[@]}" > "$tmp/sup.out" 2> "$tmp/sup.err" &
    sup=$!
    started+=("$sup")
    "$plant" "${common[@]}" --ready-timeout-s 10 > "$tmp/plant.out" 2>&1 &
    started+=($!)
    for j in $(seq 1 "$joints"); do
      [[ $j -eq $missing ]] && continue
      "$controller" --joint "$j" "${common[@]}" --ready-timeout-s 10 --idle-timeout-s 10 \
        > "$tmp/c$j.out" 2>&1 &
      started+=($!)
    done
    start=$SECONDS
    rc=0
    wait "$sup" || rc=$?
    elapsed=$((SECONDS - start))
    [[ $rc -eq 1 ]] || fail "supervisor exit $rc, expected 1"
    grep -q "controller-$missing (never seen)" "$tmp/sup.err" \
      || fail "message does not name controller-$missing: $(cat "$tmp/sup.err")"
    for j in $(seq 1 "$joints"); do
      [[ $j -eq $missing ]] && continue
      if grep -q "controller-$j (" "$tmp/sup.err"; then fail "controller-$j named, but it was there"; fi
    done
    [[ $elapsed -le 25 ]] || fail "took $elapsed s"
    log "$scenario: supervisor failed after $elapsed s: $(head -1 "$tmp/sup.err")"
    ;;
  two_domains)
    a=$1
    b=$2
    "$armloop" run --mode inprocess "$scen/payload-normalized.textproto" \
      --out "$tmp/ref-n" --no-figures > /dev/null
    "$armloop" run --mode inprocess "$scen/payload-fixed_pid-w10.textproto" \
      --out "$tmp/ref-f" --no-figures > /dev/null
    "$armloop" run --domain "$a" "$scen/payload-normalized.textproto" --out "$tmp/a" --no-figures \
      > "$tmp/a.out" 2>&1 &
    pa=$!
    started+=("$pa")
    "$armloop" run --domain "$b" "$scen/payload-fixed_pid-w10.textproto" --out "$tmp/b" --no-figures \
      > "$tmp/b.out" 2>&1 &
    pb=$!
    started+=("$pb")
    wait "$pa" || fail "run on domain $a failed"
    wait "$pb" || fail "run on domain $b failed"
    same_record "$tmp/ref-n" "$tmp/a"
    same_record "$tmp/ref-f" "$tmp/b"
    log "domains $a and $b: both records identical to their in-process references"
    ;;
  sigint)
    domain=$1
    shm_before=$(ls /dev/shm | sort)
    "$armloop" run --mode freerun --domain "$domain" "$src/tests/supervisor/data/long-40s.textproto" \
      --out "$tmp/run" --no-figures > "$tmp/run.out" 2>&1 &
    launcher=$!
    started+=("$launcher")
    # Wait (bounded) until the run is under way: the plant's loop statistics reach the log only
    # while stepping, so poll for the children instead: 4 processes whose parent is the launcher.
    children=()
    for _ in $(seq 1 200); do
      mapfile -t children < <(ps -o pid= --ppid "$launcher" | tr -d ' ')
      [[ ${#children[@]} -ge 4 ]] && break
      sleep 0.05
    done
    [[ ${#children[@]} -ge 4 ]] || fail "the launcher did not start 4 processes: ${children[*]}"
    started+=("${children[@]}")
    # Let the run reach its loop (a stop at start-up is the easier case): 40 s of free run, so
    # that the stop comes while it steps.
    wait_for_file_line "$tmp/run/record.pb" "" 30 || true
    sleep 2
    t0=$EPOCHREALTIME
    kill -INT "$launcher"
    rc=0
    wait "$launcher" || rc=$?
    stop_ms=$("$py" -c "import sys; print(round((float(sys.argv[2]) - float(sys.argv[1])) * 1000))" "$t0" "$EPOCHREALTIME")
    [[ $rc -eq 130 ]] || fail "launcher exit $rc, expected 130"
    # A stop the user asked for reads as one (issue 21): no error, nothing "failed", no process
    # killed for not stopping; the verdict is interrupted, for the stop, with no step after it
    # counted lost.
    if grep -n "\[error\]\|failed\|did not stop" "$tmp/run.out"; then fail "the stop reads as a failure"; fi
    j="$tmp/run/summary.json"
    [[ $(summary "$j" "d['verdict']['status']") == interrupted ]] || fail "verdict $(summary "$j" "d['verdict']")"
    summary "$j" "d['verdict']['problems'][0]" | grep -q "^stopped on request at step" \
      || fail "the verdict's reason: $(summary "$j" "d['verdict']['problems']")"
    lost=$(summary "$j" "d['samples_lost']")
    recorded=$(summary "$j" "d['steps_recorded']")
    [[ $lost -lt 100 ]] || fail "$lost steps counted lost after a stop at step $recorded"
    for pid in "${children[@]}"; do
      if kill -0 "$pid" 2> /dev/null; then fail "child $pid still running after the launcher exited"; fi
    done
    shm_after=$(ls /dev/shm | sort)
    # New segments only: others' may come and go meanwhile (they are not this run's).
    left=$(comm -13 <(echo "$shm_before") <(echo "$shm_after") | tr '\n' ' ')
    [[ -z $left ]] || fail "shared-memory segments left: $left"
    log "SIGINT at step $recorded: launcher exit 130 after $stop_ms ms, ${#children[@]} children gone, verdict interrupted ($lost steps lost before the stop), /dev/shm as before"
    ;;
  monitor)
    domain=$1
    # Lockstep (about 11 s for these 20000 steps here); docs/tools.md tells what this test found
    # about keep-last writer histories.
    "$armloop" run --mode lockstep --domain "$domain" "$src/tests/supervisor/data/long-40s.textproto" \
      --out "$tmp/fr" --no-figures > "$tmp/fr.out" 2>&1 &
    launcher=$!
    started+=("$launcher")
    # The run is under way once the plant's first 1 s window of loop statistics is out.
    "$armloop" echo loop_statistics --domain "$domain" --count 1 --duration-s 30 > "$tmp/stats.txt" \
      || fail "no loop statistics within 30 s"
    "$armloop" echo joint_command --joint 2 --count 5 --duration-s 20 --domain "$domain" > "$tmp/echo.txt" \
      || fail "echo: fewer than 5 commands of joint 2"
    "$armloop" top --once --domain "$domain" > "$tmp/top.txt" || fail "top --once failed"
    wait "$launcher" || fail "the run failed while watched"
    for p in plant controller-1 controller-2 supervisor; do
      grep -q "^$p " "$tmp/top.txt" || fail "top does not show $p: $(cat "$tmp/top.txt")"
    done
    rate=$(awk '$1 == "armloop/plant_state" { print $2 }' "$tmp/top.txt")
    [[ $("$py" -c "print($rate > 100)") == True ]] || fail "plant_state rate $rate/s"
    grep -q "^ *2 " "$tmp/top.txt" || fail "top has no row for joint 2"
    [[ $(wc -l < "$tmp/echo.txt") -eq 5 ]] || fail "echo printed $(wc -l < "$tmp/echo.txt") lines"
    [[ $(grep -c "^joint 2 " "$tmp/echo.txt") -eq 5 ]] || fail "echo --joint 2 printed another joint"
    grep -q '"complete": true' "$tmp/fr/summary.json" || fail "watching lost samples of the run"
    log "top --once: plant_state at $rate/s; echo: 5 commands of joint 2; run complete"
    sed 's/^/    /' "$tmp/top.txt"
    ;;
  adversarial)
    domain=$1
    injector="$build/supervisor/armloop-fault-injector"
    scenario="$src/tests/supervisor/data/long-40s.textproto"
    "$armloop" run --mode inprocess "$scenario" --out "$tmp/ref" --no-figures > /dev/null
    "$armloop" run --mode lockstep --domain "$domain" "$scenario" --out "$tmp/run" --no-figures \
      > "$tmp/run.out" 2>&1 &
    launcher=$!
    started+=("$launcher")
    # 4000 bad samples/s, twice the rate of the real commands of a lockstep run here: an unpaced
    # flood overflowed the receivers' buffers (Fast DDS rejected samples, writers blocked 2 s,
    # the record missed a sample: 2 runs in 4; docs/faults.md). That is a denial of service,
    # which only access control prevents (the secure profile, tests/hosts); this case is about
    # every bad sample being refused and counted.
    "$injector" --domain "$domain" --count 10000 --joint 2 --rate-hz 4000 > "$tmp/sent.json" \
      || fail "injector failed"
    # The run completes; the bad commands make its verdict degraded (exit 1), named.
    rc=0
    wait "$launcher" || rc=$?
    [[ $rc -eq 1 ]] || fail "the attacked run: exit $rc, expected 1 (degraded)"
    [[ $(summary "$tmp/run/summary.json" "d['verdict']['status']") == degraded ]] \
      || fail "the attacked run's verdict is not degraded"
    [[ $(summary "$tmp/run/summary.json" "d['verdict']['problems'][0]") == "the plant refused "* ]] \
      || fail "the verdict does not name the refused commands"
    # 0 applied: the record is the in-process one, byte for byte.
    same_record "$tmp/ref" "$tmp/run"
    "$py" - "$tmp/sent.json" "$tmp/run/summary.json" << 'PY' || fail "rejected counts do not match what was sent"
import json, sys
sent = json.load(open(sys.argv[1]))
got = json.load(open(sys.argv[2]))["rejected"]
assert sent["total"] == 10000, sent
for reason in ("wrong_run", "joint", "non_finite", "over_limit", "future"):
    assert got[reason] == sent[reason], (reason, got[reason], sent[reason])
assert got["stale"] + got["foreign_writer"] == sent["stale_or_foreign"], (got, sent)
assert sum(got.values()) == 10000, got
print("rejected:", got)
PY
    log "10000 bad commands: 0 applied (record identical), every one counted: $(cat "$tmp/sent.json")"
    ;;
  outside_first)
    # issue 17: an outside participant that joined before the run and answered each JointState
    # of joint 1 at once took joint 1 in 3 of 3 runs. Ours (tests/outside: Fast DDS's API and
    # defaults, the wire types only) is up before the run starts and answers first.
    domain=$1
    outside="$build/tests/outside_participant"
    # 40 s (20 000 steps, several seconds of lockstep): the supervisor starts with the run and is
    # matched with the outsider's writer when discovery gets there; a 1 s run (the payload
    # scenario under ASan) once ended before, and the verdict could only count the plant's
    # refusals, not name the writer.
    scenario="$src/tests/supervisor/data/long-40s.textproto"
    "$armloop" run --mode inprocess "$scenario" --out "$tmp/ref" --no-figures > /dev/null
    "$outside" --domain "$domain" --joint 1 --duration-s 60 > "$tmp/outside.out" 2>&1 &
    outside_pid=$!
    started+=("$outside_pid")
    for _ in $(seq 100); do
      grep -q "command writer" "$tmp/outside.out" && break
      sleep 0.1
    done
    guid=$(sed -n 's/^outside_participant: command writer //p' "$tmp/outside.out")
    [[ -n $guid ]] || fail "the outside participant did not start"
    sleep 1  # discovered before the run's processes start
    rc=0
    "$armloop" run --mode lockstep --domain "$domain" "$scenario" --out "$tmp/run" --no-figures \
      > "$tmp/run.out" 2>&1 || rc=$?
    kill -TERM "$outside_pid" 2> /dev/null || true
    wait "$outside_pid" 2> /dev/null || true
    [[ $rc -eq 1 ]] || fail "the run beside the outside participant: exit $rc, expected 1 (degraded)"
    [[ $(summary "$tmp/run/summary.json" "d['verdict']['status']") == degraded ]] \
      || fail "the verdict is not degraded"
    # ... never owned joint 1: the record is the in-process one, byte for byte ...
    same_record "$tmp/ref" "$tmp/run"
    # ... and the verdict names it by the GUID Fast DDS gives its writer, with a count.
    n=$(writer_commands "$tmp/run/summary.json" 1 "$guid")
    [[ $n -gt 0 ]] || fail "the verdict does not name writer $guid: $(summary "$tmp/run/summary.json" "d['verdict']['problems']")"
    [[ $n -gt 1000 ]] || fail "the verdict counts only $n of its commands"
    # The plant refuses every one it reads (some before the supervisor is matched with the
    # outsider, hence >=), except the answer to the final state N: the plant publishes it after
    # its last step (it carries the last torque) and reads no command after it, while the
    # supervisor may still see that answer (it did under ASan).
    refused=$(summary "$tmp/run/summary.json" "d['rejected']['foreign_writer'] + d['rejected']['stale']")
    [[ $refused -ge $((n - 1)) ]] \
      || fail "the plant refused $refused commands, the supervisor saw $n from the outsider"
    log "outside participant $guid answered first: $n commands, none applied (record identical), verdict names it"
    ;;
  impostor_plant)
    domain=$1
    outside="$build/tests/outside_participant"
    scenario="$scen/payload.textproto"
    "$armloop" run --mode inprocess "$scenario" --out "$tmp/ref" --no-figures > /dev/null
    "$outside" --domain "$domain" --joint 1 --as plant-impostor --duration-s 60 > "$tmp/outside.out" 2>&1 &
    outside_pid=$!
    started+=("$outside_pid")
    wait_for_file_line "$tmp/outside.out" "plant impostor on joint-1" 10 || fail "the impostor did not start"
    common=(--domain "$domain" --ready-timeout-s 60)
    "$supervisor" "$scenario" --mode lockstep --out "$tmp/run" --no-figures "${common[@]}" \
      > "$tmp/sup.out" 2>&1 &
    sup=$!
    started+=("$sup")
    for j in 1 2; do
      "$controller" --joint "$j" "${common[@]}" --log-level debug > "$tmp/c$j.out" 2>&1 &
      started+=($!)
    done
    # Controller 1 has the scenario and sees a JointState writer and two command readers (the
    # supervisor's and the impostor's), which is what its count asked for: 5 s without READY.
    wait_for_file_line "$tmp/c1.out" "scenario after" 20 || fail "controller 1 got no scenario"
    sleep 5
    if grep -q "controller-1: ready" "$tmp/c1.out"; then
      fail "controller 1 said READY with no plant up: $(grep "controller-1: ready" "$tmp/c1.out")"
    fi
    "$plant" "${common[@]}" > "$tmp/plant.out" 2>&1 &
    started+=($!)
    rc=0
    wait "$sup" || rc=$?
    [[ $rc -eq 0 ]] || fail "the run beside the impostor: exit $rc: $(tail -3 "$tmp/sup.out")"
    same_record "$tmp/ref" "$tmp/run"
    log "beside a plant impostor controller 1 said no READY in 5 s; with the plant up it $(grep -o 'matched after [0-9.]* s' "$tmp/c1.out" | head -1) (from its start), and the run completed, record identical"
    ;;
  cli)
    expect_exit() {  # expect_exit CODE PATTERN CMD...: exit code, and PATTERN in its output
      local code=$1 pattern=$2
      shift 2
      local rc=0
      "$@" > "$tmp/out.txt" 2>&1 || rc=$?
      [[ $rc -eq $code ]] || fail "$*: exit $rc, expected $code: $(head -3 "$tmp/out.txt")"
      grep -q -- "$pattern" "$tmp/out.txt" || fail "$*: output lacks '$pattern': $(head -3 "$tmp/out.txt")"
    }
    for b in "$plant" "$controller" "$supervisor"; do
      expect_exit 0 "--domain" "$b" --help
      expect_exit 0 "[0-9]" "$b" --version
    done
    expect_exit 2 "nope" "$plant" --nope
    expect_exit 2 "nope" "$controller" --joint 1 --nope
    expect_exit 2 "nope" "$supervisor" "$scen/payload.textproto" --nope
    expect_exit 2 "joint" "$controller"                    # --joint is required
    expect_exit 2 "joint" "$controller" --joint 17
    expect_exit 2 "SCENARIO" "$supervisor" /no/such/file.textproto
    expect_exit 2 "mode" "$supervisor" "$scen/payload.textproto" --mode sometimes
    printf 'name: "bad"\nduration_s: -1\n' > "$tmp/bad.textproto"
    expect_exit 2 "bad.textproto:2" "$supervisor" "$tmp/bad.textproto"
    expect_exit 2 "bad.textproto:2" "$armloop" run "$tmp/bad.textproto"
    expect_exit 2 "unknown profile" "$armloop" run "$scen/payload.textproto" --profile nope
    expect_exit 2 "domain" "$armloop" run "$scen/payload.textproto" --domain 999
    # An unknown command is named, with the commands there are (issue 21).
    expect_exit 2 "unknown command 'bogus' (commands: run, compare, diff, sweep, recover, gains, echo, top)" \
      "$armloop" bogus
    # top --once with no bench says so and exits 1 (it printed empty tables and exited 0). Domain
    # 121: no other case uses it.
    expect_exit 1 "no armloop bench on domain 121" "$armloop" top --once --domain 121
    log "help, version and bad input of armloop-plant, armloop-controller, armloop-supervisor, armloop run"
    ;;
  *)
    fail "unknown case"
    ;;
esac
