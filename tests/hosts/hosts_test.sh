#!/usr/bin/env bash
# armloop across hosts: each process in its own Linux network namespace (plant, controller 1..n,
# supervisor), the namespaces joined by veth pairs on a bridge (tests/hosts/lib.sh), UDPv4 only
# (no shared memory between "hosts"). Needs root; exits 77 (skipped) without it.
#   hosts_test.sh BUILD_DIR SOURCE_DIR CASE DOMAIN [ARGS]
# Cases:
#   identity DOMAIN multicast|server SCENARIO...  lockstep across the hosts, discovery by multicast
#                  (the udp profile) or through a discovery server on the supervisor host: the
#                  record is bit-identical to in-process, and the run's bytes crossed the bridge
#   freerun DOMAIN       a 5 s free run across the hosts completes; prints its latency and jitter
#   link_down_freerun DOMAIN  the same for 1 s in a free run: joint 1 lost (3 periods), held,
#                        handed back when its commands come again; the run completes
#   link_down DOMAIN [S] controller 1's link down for S s (1) and up again during a lockstep run: the
#                        plant waits (hard timeout 5 s) and resumes; 0 samples lost, the record
#                        identical to in-process; prints the time to recover after link up
#   rate_limit DOMAIN    controller 1's link limited by tbf (both directions): lockstep completes,
#                        identical to in-process; prints the rate
#   secure DOMAIN        DDS Security (scripts/make-pki): a secured lockstep run gives the record of
#                        the unsecured one; tcpdump on the bridge sees a known torque value's bytes
#                        in the unsecured run and not in the secured one
#   intruder DOMAIN      during a secured run, a participant without a valid identity (the udp
#                        profile; and one with a certificate of another CA) receives 0 samples; its
#                        commands change nothing (the record is the in-process one); the read-only
#                        identity cannot create a command writer; controller 1's identity cannot
#                        write into joint 2's partition, and joint-2 commands it writes into its
#                        own are refused by the plant
set -euo pipefail
build=$(cd "$1" && pwd)
src=$(cd "$2" && pwd)
case_name=$3
domain=$4
shift 4
source "$src/tests/hosts/lib.sh"
hosts_check_root
armloop="$build/supervisor/armloop"
supervisor="$build/supervisor/armloop-supervisor"
plant="$build/plant_service/armloop-plant"
controller="$build/controller_service/armloop-controller"
# The bad-command injector: a shipped tool now (supervisor/), a test tool before.
injector="$build/supervisor/armloop-fault-injector"
[[ -x $injector ]] || injector="$build/tests/armloop-test-injector"
scen="$src/supervisor/scenarios"
py_=/usr/bin/python3
limit=180  # every process of a case ends within this many seconds, whatever happens
tmp=$(mktemp -d)
cleanup() {
  hosts_down
  rm -rf "$tmp"
}
trap cleanup EXIT
trap 'exit 130' INT TERM
fail() {
  echo "hosts[$case_name]: FAIL: $*" >&2
  for f in "$tmp"/*.log; do
    [[ -e $f ]] || continue
    echo "--- $(basename "$f") (last lines)" >&2
    tail -5 "$f" >&2
  done
  exit 1
}
log() { echo "hosts[$case_name]: $*"; }

same_record() {
  cmp -s "$1/record.csv" "$2/record.csv" || fail "record.csv differs: $1 vs $2"
  cmp -s "$1/events.csv" "$2/events.csv" || fail "events.csv differs: $1 vs $2"
}
summary() { "$py_" -c "import json,sys; d=json.load(open(sys.argv[1])); print($2)" "$1"; }
inprocess() {  # inprocess SCENARIO_FILE OUT: the reference record
  "$armloop" run --mode inprocess "$1" --out "$2" --no-figures > /dev/null
}
joints_of() {
  local n
  n=$(grep -c "links {" "$1" || true)
  [[ $n -gt 0 ]] || n=2
  echo "$n"
}

# bench MODE SCENARIO_FILE OUT [PROFILE_OF_HOST_FUNCTION]: supervisor, plant and one controller
# per joint, each on its host; waits for the supervisor, returns its exit code. The profile of
# each process is "$(profile_of HOST)" (default: the udp profile everywhere).
profile_of() { echo udp; }
# How long each process waits for the others to match (its flags): the defaults (30 s) unless a
# case needs more.
wait_flags=()
sup_pid=""
bench_pids=()
bench_start() {
  local mode=$1 scenario=$2 out=$3 joints
  joints=$(joints_of "$scenario")
  bench_pids=()
  host_run sup "$limit" "$tmp/supervisor.log" "$supervisor" "$scenario" --mode "$mode" --out "$out" \
    --no-figures --domain "$domain" --profile "$(profile_of sup)" ${wait_flags[@]+"${wait_flags[@]:0:2}"}
  sup_pid=$host_last_pid
  host_run plant "$limit" "$tmp/plant.log" "$plant" --domain "$domain" --profile "$(profile_of plant)" \
    ${wait_flags[@]+"${wait_flags[@]}"}
  bench_pids+=("$host_last_pid")
  for j in $(seq 1 "$joints"); do
    host_run "c$j" "$limit" "$tmp/controller-$j.log" "$controller" --joint "$j" --domain "$domain" \
      --profile "$(profile_of "c$j")" ${wait_flags[@]+"${wait_flags[@]}"}
    bench_pids+=("$host_last_pid")
  done
}
# bench_wait: the supervisor's exit code, once the plant and controllers have ended too.
bench_wait() {
  local rc=0 pid
  wait "$sup_pid" || rc=$?
  for pid in "${bench_pids[@]}"; do wait "$pid" || true; done
  return $rc
}

# wait_for_log FILE PATTERN SECONDS: bounded poll
wait_for_log() {
  for _ in $(seq 1 $(($3 * 20))); do
    grep -q "$2" "$1" 2> /dev/null && return 0
    sleep 0.05
  done
  return 1
}


# Security: the PKI of this test, and each host's own identity (scripts/make-pki's per-participant
# secure.xml).
secure_profiles() {
  "$src/scripts/make-pki" "$tmp/pki" --joints 2 > /dev/null
  # Fast DDS 2.9 resends a lost authentication handshake after 0.5 s, doubling each time (not
  # configurable): two or three lost at start-up put the match past the default 30 s (seen once
  # in CI-like runs: nothing matched in 30 s). 75 s covers seven resends (docs/multi-host.md).
  wait_flags=(--ready-timeout-s 75 --scenario-timeout-s 75)
  profile_of() {
    case $1 in
      sup) echo "$tmp/pki/supervisor/secure.xml" ;;
      plant) echo "$tmp/pki/plant/secure.xml" ;;
      c*) echo "$tmp/pki/controller-${1#c}/secure.xml" ;;
    esac
  }
}
# capture_start NAME / capture_stop: tcpdump on the bridge (every frame between the hosts).
capture_pid=""
capture_start() {
  host_run br 120 "$tmp/tcpdump-$1.log" /usr/bin/tcpdump -i br0 -U -n -s 0 -w "$tmp/$1.pcap" udp
  capture_pid=$host_last_pid
  wait_for_log "$tmp/tcpdump-$1.log" "listening on" 10 || fail "tcpdump did not start"
}
capture_stop() {
  sleep 0.2
  kill -TERM "$capture_pid" 2> /dev/null || true
  wait "$capture_pid" || true
}
# torque_hits RECORD_DIR PCAP: how many of joint 1's first 200 nonzero torques u1 (the bytes of
# the double, little-endian, as CDR carries JointCommand.torque here) occur in the capture.
torque_hits() {
  "$py_" - "$1/record.csv" "$2" << 'PY'
import csv, struct, sys
rows = csv.DictReader(open(sys.argv[1]))
values = []
for r in rows:
    u = float(r["u1"])
    if u != 0.0 and u not in values:
        values.append(u)
    if len(values) == 200:
        break
data = open(sys.argv[2], "rb").read()
print(sum(1 for u in values if struct.pack("<d", u) in data), len(values), len(data))
PY
}

case $case_name in
  identity)
    discovery=$1
    shift
    hosts_up "$domain" 2
    if [[ $discovery == server ]]; then
      # The shipped discovery-server profile with the server's address changed, as docs say.
      server=$(hosts_addr_of sup)
      sed "s/127\.0\.0\.1/$server/" "$src/config/dds/discovery-server.xml" > "$tmp/ds.xml"
      host_run sup "$limit" "$tmp/discovery-server.log" /usr/bin/fast-discovery-server -i 0 \
        -l "$server" -p 11811
      profile_of() { echo "$tmp/ds.xml"; }
    fi
    for s in "$@"; do
      inprocess "$scen/$s.textproto" "$tmp/$s-inprocess"
      tx0=$(host_tx_bytes plant)
      bench_start lockstep "$scen/$s.textproto" "$tmp/$s-hosts"
      bench_wait || fail "$s: lockstep run across hosts failed"
      tx=$(($(host_tx_bytes plant) - tx0))
      same_record "$tmp/$s-inprocess" "$tmp/$s-hosts"
      j="$tmp/$s-hosts/summary.json"
      [[ $(summary "$j" "d['complete']") == True ]] || fail "$s: incomplete"
      hosts=$(summary "$j" "' '.join(sorted(p['host'] for p in d['timing']['processes']))")
      [[ $hosts == "c1 c2 plant" ]] || fail "$s: processes on hosts '$hosts'"
      steps=$(summary "$j" "d['steps_expected']")
      # The plant's host sent at least one state sample per step and joint over its link.
      [[ $tx -gt $((steps * 2 * 40)) ]] || fail "$s: the plant sent only $tx bytes over its link"
      log "$s ($discovery discovery): record identical to in-process; $(summary "$j" \
        "'%.0f steps/s, latency p50 %.0f us p99 %.0f us' % (d['timing']['steps_per_second'], \
        d['timing']['latency_us']['p50'], d['timing']['latency_us']['p99'])"); plant sent $tx bytes"
    done
    ;;
  freerun)
    hosts_up "$domain" 2
    bench_start freerun "$src/tests/supervisor/data/freerun-5s.textproto" "$tmp/fr"
    rc=0
    bench_wait || rc=$?
    # A joint whose commands fall 3 periods behind is put in safe hold and handed back (faults
    # issue): the run completes with verdict degraded, exit 1, naming each loss. On this loaded
    # 2-core VM that happens now and then in a free run; it is counted here, not a failure of the
    # hosts (any other problem is).
    if [[ $rc -eq 1 ]] && [[ $(summary "$tmp/fr/summary.json" \
      "all(' without a scripted fault' in p for p in d['verdict']['problems'])") == True ]]; then
      rc=0
    fi
    [[ $rc -eq 0 ]] || fail "free run across hosts failed (exit $rc)"
    j="$tmp/fr/summary.json"
    [[ $(summary "$j" "d['steps_recorded']") == 2500 ]] || fail "steps_recorded"
    [[ $(summary "$j" "d['complete']") == True ]] || fail "incomplete: $(summary "$j" "d['samples_lost']") lost"
    [[ $(summary "$j" "abs(d['timing']['period_us']['mean'] - 2000) < 100") == True ]] \
      || fail "mean period $(summary "$j" "d['timing']['period_us']['mean']") us"
    log "free run across hosts: $(summary "$j" "'latency p50 %.0f us p99 %.0f us max %.0f us; period mean %.1f us, jitter (stddev) %.1f us, max %.0f us; missed deadlines %d; joints lost (safe hold, unscripted) %d' % (d['timing']['latency_us']['p50'], d['timing']['latency_us']['p99'], d['timing']['latency_us']['max'], d['timing']['period_us']['mean'], d['timing']['period_us']['stddev'], d['timing']['period_us']['max'], d['timing']['missed_deadlines'], len([f for f in d.get('faults', []) if not f.get('scripted')]))")"
    ;;
  link_down_freerun)
    # Free-run: controller 1's link down for 1 s at about 2 s: the plant loses joint 1 within 3
    # periods, holds it (the scenario's fallback), and hands it back once commands come again.
    scenario="$src/tests/hosts/data/link-10s.textproto"
    hosts_up "$domain" 2
    bench_start freerun "$scenario" "$tmp/run"
    wait_for_log "$tmp/supervisor.log" "step 1000/5000" 60 || fail "the run did not reach step 1000"
    step_down=$(( $(date +%s%N) ))
    host_link c1 down
    sleep 1
    host_link c1 up
    step_up=$(( $(date +%s%N) ))
    # An unscripted loss: the run goes on (and completes), its verdict degraded, exit 1.
    rc=0
    bench_wait || rc=$?
    j="$tmp/run/summary.json"
    [[ $rc -eq 1 ]] || fail "the free run did not survive 1 s without controller 1's link (exit $rc)"
    [[ $(summary "$j" "d['verdict']['status']") == degraded ]] || fail "verdict not degraded"
    summary "$j" "[p for p in d['verdict']['problems'] if p.startswith('joint 1 lost')][0]" \
      > /dev/null || fail "the verdict does not name joint 1's loss"
    [[ $(summary "$j" "d['complete']") == True ]] || fail "incomplete: $(summary "$j" "d['samples_lost']") lost"
    out=$("$py_" - "$j" "$(( (step_up - step_down) / 1000000 ))" << 'PY'
import json, sys
d = json.load(open(sys.argv[1]))
down_ms = int(sys.argv[2])
# The outage: the loss of joint 1 that lasted longest (others are the loaded VM's late answers).
losses = [f for f in d["faults"] if f["joint"] == 1 and f["handover_step"] is not None]
if not losses:
    sys.exit("joint 1 never lost and back: %s" % d["faults"])
f = max(losses, key=lambda f: f["handover_step"] - f["lost_step"])
held_ms = 2 * (f["handover_step"] - f["lost_step"])
if held_ms < 0.5 * down_ms:
    sys.exit("joint 1 held %d ms for a %d ms outage" % (held_ms, down_ms))
print("lost at step %d (%d periods after its newest command), held %d ms for a %d ms outage, "
      "back at step %d, live at %s, torque step at hand-over %s N·m"
      % (f["lost_step"], f["detect_periods"], held_ms, down_ms, f["handover_step"],
         f["live_step"], f["handover_jump_nm"]))
PY
) || fail "$out"
    log "free run, controller 1's link down 1 s: $out"
    ;;
  link_down)
    down_s=${1:-1}
    scenario="$src/tests/hosts/data/link-10s.textproto"
    hosts_up "$domain" 2
    inprocess "$scenario" "$tmp/ref"
    # A watcher on the plant's host stamps every joint-1 command it sees with the wall clock.
    host_run plant "$limit" "$tmp/echo.log" bash -c \
      '"$@" | while IFS= read -r l; do echo "$EPOCHREALTIME $l"; done' bash \
      "$armloop" echo joint_command --joint 1 --duration-s 120 --domain "$domain" --profile udp
    bench_start lockstep "$scenario" "$tmp/run"
    wait_for_log "$tmp/supervisor.log" "step 1000/5000" 60 || fail "the run did not reach step 1000"
    t_down=$EPOCHREALTIME
    host_link c1 down
    sleep "$down_s"
    host_link c1 up
    t_up=$EPOCHREALTIME
    bench_wait || fail "the run did not survive $down_s s without controller 1's link"
    same_record "$tmp/ref" "$tmp/run"
    j="$tmp/run/summary.json"
    [[ $(summary "$j" "d['samples_lost']") == 0 ]] || fail "samples lost"
    [[ $(summary "$j" "d['complete']") == True ]] || fail "incomplete"
    soft=$(summary "$j" "d['timing']['soft_timeouts']")
    [[ $soft -ge 1 ]] || fail "no soft timeout: the link was not down during the loop"
    recover=$("$py_" - "$tmp/echo.log" "$t_down" "$t_up" << 'PY'
import sys
down, up = float(sys.argv[2]), float(sys.argv[3])
times = []
for line in open(sys.argv[1]):
    parts = line.split()
    try:
        times.append(float(parts[0]))
    except (ValueError, IndexError):
        pass
after = [t for t in times if t > up]
before = [t for t in times if t < down]
print("%.3f %.3f" % (after[0] - up if after else -1, (after[0] - before[-1]) if after and before else -1))
PY
)
    read -r t_recover gap <<< "$recover"
    [[ $t_recover != -1* ]] || fail "no joint-1 command seen after the link came back"
    log "link of controller 1 down for $("$py_" -c "print('%.2f' % ($t_up - $t_down))") s at step >= 1000:" \
      "run complete, 0 lost, record identical to in-process; soft timeouts $soft;" \
      "first joint-1 command $t_recover s after link up (commands stopped for $gap s)"
    ;;
  rate_limit)
    rate=${1:-1mbit}
    hosts_up "$domain" 2
    scenario="$scen/payload.textproto"
    inprocess "$scenario" "$tmp/ref"
    # Both directions of controller 1's link: its egress and the bridge port's egress towards it.
    dev=$(hosts_if_of c1)
    ip -n "$(hosts_ns_of c1)" link set "$dev" up
    tc -n "$(hosts_ns_of c1)" qdisc add dev "$dev" root tbf rate "$rate" burst 16kb latency 100ms
    tc -n "$(hosts_ns_of br)" qdisc add dev "${dev}b" root tbf rate "$rate" burst 16kb latency 100ms
    bench_start lockstep "$scenario" "$tmp/run"
    bench_wait || fail "lockstep run over a $rate link failed"
    same_record "$tmp/ref" "$tmp/run"
    j="$tmp/run/summary.json"
    [[ $(summary "$j" "d['complete']") == True ]] || fail "incomplete"
    drops=$(tc -n "$(hosts_ns_of c1)" -s qdisc show dev "$dev" | grep -o 'dropped [0-9]*' | head -1)
    log "controller 1's link at $rate (tbf, both directions): record identical to in-process;" \
      "$(summary "$j" "'%.0f steps/s, latency p50 %.0f us p99 %.0f us' % (d['timing']['steps_per_second'], d['timing']['latency_us']['p50'], d['timing']['latency_us']['p99'])"); tbf $drops"
    ;;
  secure)
    scenario="$scen/payload.textproto"
    hosts_up "$domain" 2
    inprocess "$scenario" "$tmp/ref"
    capture_start plain
    bench_start lockstep "$scenario" "$tmp/plain"
    bench_wait || fail "unsecured run failed"
    capture_stop
    secure_profiles
    capture_start secure
    bench_start lockstep "$scenario" "$tmp/secure"
    bench_wait || fail "secured run failed"
    capture_stop
    same_record "$tmp/ref" "$tmp/plain"
    same_record "$tmp/plain" "$tmp/secure"
    [[ $(summary "$tmp/secure/summary.json" "d['complete']") == True ]] || fail "secured run incomplete"
    read -r hits_plain n bytes_plain <<< "$(torque_hits "$tmp/plain" "$tmp/plain.pcap")"
    read -r hits_secure _ bytes_secure <<< "$(torque_hits "$tmp/secure" "$tmp/secure.pcap")"
    [[ $hits_plain -ge $((n * 9 / 10)) ]] \
      || fail "only $hits_plain of $n torque values in the unsecured capture: is it the right link?"
    [[ $hits_secure -eq 0 ]] || fail "$hits_secure of $n torque values readable in the secured capture"
    rate() { summary "$1/summary.json" "'%.0f steps/s, latency p50 %.0f us p99 %.0f us, wall %.1f s' % (d['timing']['steps_per_second'], d['timing']['latency_us']['p50'], d['timing']['latency_us']['p99'], d['timing']['wall_time_s'])"; }
    log "secured record identical to unsecured and in-process"
    log "torque bytes on the bridge: unsecured $hits_plain/$n ($bytes_plain B captured), secured $hits_secure/$n ($bytes_secure B)"
    log "unsecured: $(rate "$tmp/plain")"
    log "secured:   $(rate "$tmp/secure")"
    ;;
  intruder)
    # 40 s (20000 steps, about 25 s secured here): the intruders' joins (secured handshakes, a
    # few seconds each, one after another) all happen while the plant still steps; with 10 s a
    # faster bench ended before the last injector's 200 commands reached it.
    scenario="$src/tests/hosts/data/intruder-40s.textproto"
    hosts_extra="x1 x2 x3"
    hosts_up "$domain" 2
    inprocess "$scenario" "$tmp/ref"
    secure_profiles
    "$src/scripts/make-pki" "$tmp/rogue" --joints 2 --name rogue > /dev/null
    bench_start lockstep "$scenario" "$tmp/run"
    wait_for_log "$tmp/supervisor.log" "step 2000/20000" 120 || fail "the secured run did not reach step 2000"
    echo_pids=()
    echo_on() {  # echo_on HOST NAME PROFILE: 3 s of joint commands and plant states seen
      host_run "$1" 60 "$tmp/echo-$2-cmd.log" "$armloop" echo joint_command --duration-s 3 \
        --domain "$domain" --profile "$3"
      echo_pids+=("$host_last_pid")
      host_run "$1" 60 "$tmp/echo-$2-state.log" "$armloop" echo plant_state --duration-s 3 \
        --domain "$domain" --profile "$3"
      echo_pids+=("$host_last_pid")
    }
    echo_on x1 none udp                                      # no security at all
    echo_on x2 rogue "$tmp/rogue/monitor/secure.xml"         # a certificate of another CA
    echo_on x3 monitor "$tmp/pki/monitor/secure.xml"         # the bench's read-only identity
    # A participant without identity tries to write commands: it never gets the scenario.
    host_run x1 60 "$tmp/inject-none.log" "$injector" --domain "$domain" \
      --profile udp --count 1000 --joint 2
    inject_none=$host_last_pid
    # The read-only identity may not create a command writer at all (local access control).
    rc=0
    ip netns exec "$(hosts_ns_of x3)" timeout 60 "$injector" \
      --domain "$domain" --profile "$tmp/pki/monitor/secure.xml" --count 10 --joint 2 \
      > "$tmp/inject-monitor.log" 2>&1 || rc=$?
    [[ $rc -ne 0 ]] || fail "the monitor identity wrote commands"
    grep -q "cannot create a writer on armloop/joint_command" "$tmp/inject-monitor.log" \
      || fail "monitor injector: $(tail -2 "$tmp/inject-monitor.log")"
    # Controller 1's identity may not write into joint 2's partition: access control refuses
    # the writer (joint commands travel in partition joint-<i>, granted to controller i only).
    rc=0
    ip netns exec "$(hosts_ns_of x2)" timeout 60 "$injector" --domain "$domain" \
      --profile "$tmp/pki/controller-1/secure.xml" --count 200 --joint 2 \
      > "$tmp/inject-c1-2.log" 2>&1 || rc=$?
    [[ $rc -ne 0 ]] || fail "controller 1's identity wrote into joint 2's partition"
    grep -q "cannot create a writer on armloop/joint_command in partition joint-2" "$tmp/inject-c1-2.log" \
      || fail "controller-1 injector on joint 2: $(tail -2 "$tmp/inject-c1-2.log")"
    # In its own partition it may write, but a joint-2 command there is a foreign writer's to
    # the plant: all 200 refused (--as-joint: the joint field it writes).
    ip netns exec "$(hosts_ns_of x2)" timeout 60 "$injector" --domain "$domain" \
      --profile "$tmp/pki/controller-1/secure.xml" --count 200 --joint 1 --as-joint 2 \
      > "$tmp/inject-c1.json" 2> "$tmp/inject-c1.log" || fail "controller-1 injector failed"
    for pid in "${echo_pids[@]}"; do wait "$pid" || fail "a watcher failed (exit $?)"; done
    # Controller 1's foreign commands are refused, and make the run degraded (exit 1).
    rc=0
    bench_wait || rc=$?
    [[ $rc -eq 1 ]] || fail "the secured run with intruders around: exit $rc, expected 1 (degraded)"
    [[ $(summary "$tmp/run/summary.json" "d['verdict']['status']") == degraded ]] \
      || fail "verdict not degraded"
    same_record "$tmp/ref" "$tmp/run"
    rejected=$(summary "$tmp/run/summary.json" "sum(d['rejected'].values())")
    [[ $rejected -eq 200 ]] || fail "the plant refused $rejected of controller 1's 200 commands"
    count() { grep -c "$2" "$tmp/echo-$1.log" || true; }
    n_mon=$(($(count monitor-cmd "^joint ") + $(count monitor-state "step")))
    [[ $n_mon -gt 0 ]] || fail "the bench's monitor identity saw nothing: the probe is broken"
    for who in none rogue; do
      n=$(($(count "$who-cmd" "^joint ") + $(count "$who-state" "step")))
      [[ $n -eq 0 ]] || fail "intruder ($who) received $n samples"
    done
    rc=0
    wait "$inject_none" || rc=$?
    if [[ $rc -eq 0 ]] || ! grep -q "no scenario" "$tmp/inject-none.log"; then
      fail "unauthenticated injector: exit $rc: $(tail -2 "$tmp/inject-none.log")"
    fi
    log "secured run with intruders: record identical to in-process; samples received in 3 s:" \
      "no identity 0, identity of another CA 0, the bench's monitor identity $n_mon"
    log "unauthenticated injector: never got the scenario, wrote nothing; read-only identity:" \
      "cannot create a command writer (access control)"
    log "controller 1's identity: no writer in joint 2's partition (access control); 200 joint-2" \
      "commands in its own partition all refused by the plant's gate: $(summary "$tmp/run/summary.json" "d['rejected']")"
    ;;
  *)
    fail "unknown case"
    ;;
esac
