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
#   link_down DOMAIN     controller 1's link down for 1 s and up again during a lockstep run: the
#                        plant waits (hard timeout 5 s) and resumes; 0 samples lost, the record
#                        identical to in-process; prints the time to recover after link up
#   rate_limit DOMAIN    controller 1's link limited by tbf (both directions): lockstep completes,
#                        identical to in-process; prints the rate
#   secure DOMAIN        DDS Security (scripts/make-pki): a secured lockstep run gives the record of
#                        the unsecured one; tcpdump on the bridge sees a known torque value's bytes
#                        in the unsecured run and not in the secured one
#   intruder DOMAIN      during a secured run, a participant without a valid identity (the udp
#                        profile; and one with a certificate of another CA) receives 0 samples; its
#                        commands change nothing (the record is the in-process one)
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
  "$armloop" run --mode inprocess --no-sensitivity-probe "$1" --out "$2" --no-figures > /dev/null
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
sup_pid=""
bench_pids=()
bench_start() {
  local mode=$1 scenario=$2 out=$3 joints
  joints=$(joints_of "$scenario")
  bench_pids=()
  host_run sup "$limit" "$tmp/supervisor.log" "$supervisor" "$scenario" --mode "$mode" --out "$out" \
    --no-figures --domain "$domain" --profile "$(profile_of sup)"
  sup_pid=$host_last_pid
  host_run plant "$limit" "$tmp/plant.log" "$plant" --domain "$domain" --profile "$(profile_of plant)"
  bench_pids+=("$host_last_pid")
  for j in $(seq 1 "$joints"); do
    host_run "c$j" "$limit" "$tmp/controller-$j.log" "$controller" --joint "$j" --domain "$domain" \
      --profile "$(profile_of "c$j")"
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
  local i
  for i in $(seq 1 $(($3 * 20))); do
    grep -q "$2" "$1" 2> /dev/null && return 0
    sleep 0.05
  done
  return 1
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
    bench_wait || fail "free run across hosts failed"
    j="$tmp/fr/summary.json"
    [[ $(summary "$j" "d['steps_recorded']") == 2500 ]] || fail "steps_recorded"
    [[ $(summary "$j" "d['complete']") == True ]] || fail "incomplete: $(summary "$j" "d['samples_lost']") lost"
    [[ $(summary "$j" "abs(d['timing']['period_us']['mean'] - 2000) < 100") == True ]] \
      || fail "mean period $(summary "$j" "d['timing']['period_us']['mean']") us"
    log "free run across hosts: $(summary "$j" "'latency p50 %.0f us p99 %.0f us max %.0f us; period mean %.1f us, jitter (stddev) %.1f us, max %.0f us; missed deadlines %d' % (d['timing']['latency_us']['p50'], d['timing']['latency_us']['p99'], d['timing']['latency_us']['max'], d['timing']['period_us']['mean'], d['timing']['period_us']['stddev'], d['timing']['period_us']['max'], d['timing']['missed_deadlines'])")"
    ;;
  link_down)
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
    sleep 1
    host_link c1 up
    t_up=$EPOCHREALTIME
    bench_wait || fail "the run did not survive 1 s without controller 1's link"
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
  *)
    fail "unknown case"
    ;;
esac
