#!/usr/bin/env bash
# Fault suites (docs/faults.md): real processes over Fast DDS on loopback, killed by their PID.
#   faults_test.sh BUILD_DIR SOURCE_DIR CASE DOMAIN [ARGS]
# Cases:
#   kill_freerun DOMAIN SEED RUNS KILLS [DT]  RUNS free runs (2 s per kill), each with KILLS
#                 scripted SIGKILLs of a controller at seeded random steps, each restarted 0.2 s
#                 later: every kill is detected within the bound and held, every restart resumes
#                 from its checkpoint and hands over within the torque-step bound, no NaN, the
#                 record is complete. DT: the step (default the paper's 0.002 s); 0.01 for
#                 ThreadSanitizer builds, whose DDS is too slow for 3 periods of 2 ms
#   kill_lockstep DOMAIN   a 20 s lockstep run with controller 1 killed: lost after the lockstep
#                 timeout, held, back (resumed) after its restart, the run completes
#   restart_delays DOMAIN LOAD  the README's fault demo (fault-kill-restart, free-run, UDP) with the
#                 restart after 0.1, 0.3 (as shipped), 0.5, 1 and 2 s: 5 trials, LOAD 0 on a quiet machine, 1 beside two
#                 busy loops at nice 19 (bounded by the case): the arm is never lost — after the hand-over the
#                 error never exceeds 1.5 times its value at the hand-over + 0.02 rad and is back
#                 in the 0.01 rad band within 1 s; the verdict is never diverged, and anything else
#                 it says is a loss it names
#   drop_window DOMAIN     joint 2's commands dropped for 0.2 s in a free run: lost, held, back
#   plant_kill DOMAIN      SIGKILL of the plant mid-run: nobody hangs, the supervisor keeps what it
#                 recorded and says the plant vanished
#   supervisor_kill DOMAIN SIGKILL of the supervisor mid-run: the plant ends the run itself, the
#                 controllers follow; a new run on the same domain then works
#   plant_restart DOMAIN   a second plant started mid-run refuses to join; the run completes
#   shm_clean DOMAIN       lockstep runs over shared memory (the default profile) with a process
#                 killed by SIGKILL (a scripted controller kill and restart, a controller and the
#                 supervisor killed by PID): no Fast DDS file of the run is left in /dev/shm
#   supervisor_kill_record DOMAIN  SIGKILL of the supervisor at 20, 50 and 80 % of a lockstep run
#                 over shared memory (docs/faults.md, "Durable records"): the directory is refused
#                 as --out until recovered; `armloop recover` gives the summary (verdict
#                 interrupted) of at least every step the plant made up to 1 s before the kill,
#                 each equal to the in-process run's (`armloop diff`); no Fast DDS file left
set -euo pipefail
build=$1
src=$2
case_name=$3
shift 3
# shm_clean runs in a /dev/shm of its own where it may (a mount namespace with a fresh tmpfs:
# only this test's processes write there, so "nothing left" is exact); else, or with
# ARMLOOP_SHM_HOST=1, in the host's, where it counts only new files no live process maps or holds
# open (another bench's process killed meanwhile would count too).
if [[ ($case_name == shm_clean || $case_name == supervisor_kill_record) && -z ${ARMLOOP_PRIVATE_SHM:-} && -z ${ARMLOOP_SHM_HOST:-} ]] \
    && unshare -m --propagation private true 2> /dev/null; then
  exec unshare -m --propagation private bash -c \
    'mount -t tmpfs -o size=256m armloop-shm /dev/shm && ARMLOOP_PRIVATE_SHM=1 exec bash "$@"' \
    _ "$0" "$build" "$src" "$case_name" "$@"
fi
suite=faults
source "$src/tests/supervisor/lib.sh"

# child_of LAUNCHER NAME: the PID of the launcher's child running NAME (bounded wait).
child_of() {
  for _ in $(seq 1 200); do
    pid=$(ps -o pid=,comm= --ppid "$1" | awk -v n="$2" '$2 == n { print $1; exit }')
    [[ -n $pid ]] && { echo "$pid"; return 0; }
    sleep 0.05
  done
  return 1
}

# shm_files: the Fast DDS shared-memory files now, one a line.
shm_files() { ls -A /dev/shm | grep -E '^(sem\.)?fast(rtps|_datasharing)_' | sort || true; }
# left BEFORE: the files new since BEFORE that no live process maps or holds open. In a private
# /dev/shm only this test's processes see the files, and it asks once they have all exited: no
# look into other processes' maps then (reading them holds their memory-map lock: another
# bench's loop would stall).
left() {
  local used=""
  if [[ -z ${ARMLOOP_PRIVATE_SHM:-} ]]; then
    used=$( (cat /proc/[0-9]*/maps; ls -l /proc/[0-9]*/fd) 2> /dev/null \
      | grep -o '/dev/shm/[^ ]*' | sed 's#/dev/shm/##' | sort -u)
  fi
  comm -13 <(echo "$1") <(shm_files) | comm -23 - <(echo "$used") | tr '\n' ' '
}

# wait_running DOMAIN: until the plant's first window of loop statistics is out (the run steps).
wait_running() {
  "$armloop" echo loop_statistics --domain "$1" --count 1 --duration-s 30 > /dev/null \
    || fail "the run did not start within 30 s"
}

# check_run DIR: no NaN in any q or u of the record, the record complete.
check_run() {
  "$py" - "$1" << 'PY' || fail "record check: $1"
import csv, math, re, sys, json
d = sys.argv[1]
rows = list(csv.DictReader(open(d + "/record.csv")))
plant = re.compile(r"^(q|qdot|u|qmeas|qdotmeas)[0-9]+$")  # the arm's and the applied torque
bad = [(r["t"], c) for r in rows for c, v in r.items()
       if plant.match(c) and not math.isfinite(float(v))]
if bad:
    sys.exit("non-finite values: %s" % bad[:5])
s = json.load(open(d + "/summary.json"))
if not s["complete"]:
    sys.exit("incomplete: %d lost" % s["samples_lost"])
PY
}

case $case_name in
  kill_freerun)
    domain=$1 seed=$2 runs=$3 kills=$4 dt=${5:-0.002}
    limit=400 ramp=50
    detect=()
    jumps=()
    for r in $(seq 1 "$runs"); do
      # Seeded kill times, one per 2 s slot: restart 0.2 s later; a restarted process took up to
      # 1.3 s to resume under AddressSanitizer, and must have before the next kill.
      "$py" - "$seed" "$r" "$kills" "$limit" "$ramp" "$dt" > "$tmp/kill-$r.textproto" << 'PY'
import random, sys
seed, run, kills, limit, ramp = (int(a) for a in sys.argv[1:6])
dt = float(sys.argv[6])
rng = random.Random(seed * 1000 + run)
print('name: "kill-freerun-%d"' % run)
print('duration_s: %.1f' % (0.5 + 2.0 * kills + 1.0))
print('reference { paper_eq23 {} }')
print('events { t_s: 2.0 payload { mass_kg: 8 } }')
# The initial bandwidth the loop rate can hold: at dt = 10 ms, 10 rad/s was marginal (in-process
# 0.29 rad max error with the torque at its limit) and a joint held 0.5 s made the arm spin
# (57 rad; under ASan the record went non-finite); 5 rad/s stays within 0.2 rad through the same
# losses (docs/faults.md).
omega = 10 if dt <= 0.002 else 5
print('controller { joint: 0 neuro_pid { variant: "normalized" initial_gains { omega_rad_s: %g } } }'
      % omega)
print('seed: %d' % run)
print('arm { dt: %g }' % dt)
print('torque_limit: %d' % limit)
print('faults {')
print('  fallback: "hold" ramp_steps: %d checkpoint_period_s: 0.05' % ramp)
for i in range(kills):
    t = 0.5 + 2.0 * i + rng.uniform(0.0, 0.5)
    print('  script { t_s: %.3f joint: %d kill_controller { restart_after_s: 0.2 } }'
          % (t, rng.choice([1, 2])))
print('}')
# The kills are the point: allowed. A restart costs the plant's loop periods on 2 cores (the
# restarted process and its discovery): up to 5 % of them may be missed.
print('expect { allow_scripted_loss: true max_missed_deadline_share: 0.05 }')
PY
      rc=0
      # UDP: over shared memory a process restarted after SIGKILL took 0.5-2.1 s to discover the
      # others (docs/faults.md); over UDP 0.1 s.
      "$armloop" run --mode freerun --profile udp --domain "$domain" "$tmp/kill-$r.textproto" --out "$tmp/run-$r" \
        --no-figures > "$tmp/run-$r.out" 2>&1 || rc=$?
      rc=$(brief_losses_only "$tmp/run-$r/summary.json" "$rc")
      [[ $rc -eq 0 ]] || fail "run $r: exit $rc"
      check_run "$tmp/run-$r"
      resumed=$(grep -c "resumed from the checkpoint of step" "$tmp/run-$r.out" || true)
      [[ $resumed -eq $kills ]] || fail "run $r: $resumed of $kills restarts resumed from a checkpoint"
      # Per kill: the joint is lost (in safe hold) within 3 periods of the step the launcher saw
      # (+2: that step is the plant's as last seen, up to 2 periods old), and the restarted
      # controller takes over with a first ramp step within 2 limit / (ramp + 1) (+1 N·m: the
      # fallback's own change).
      out=$("$py" - "$tmp/run-$r" "$limit" "$ramp" << 'PY'
import csv, json, sys
d, limit, ramp = sys.argv[1], float(sys.argv[2]), int(sys.argv[3])
acts = list(csv.DictReader(open(d + "/faults.csv")))
faults = json.load(open(d + "/summary.json"))["faults"]
bound = 2 * limit / (ramp + 1) + 1.0
kills = [a for a in acts if a["action"] == "kill_controller"]
restarts = [a for a in acts if a["action"] == "restart_controller"]
lines = []
for n, kill in enumerate(kills):
    j, seen = int(kill["joint"]), int(kill["plant_step"])
    # The loss covering the kill: the last one of this joint at or before seen + 5.
    losses = [f for f in faults if f["joint"] == j and f["lost_step"] <= seen + 5]
    if not losses:
        sys.exit("joint %d killed at step %d: no loss recorded" % (j, seen))
    f = losses[-1]
    back = f["handover_step"]
    if back is not None and back < seen:
        sys.exit("joint %d killed at step %d: not held (back at %d)" % (j, seen, back))
    if f["detect_periods"] != 3:
        sys.exit("joint %d: detected %d periods after its newest command" % (j, f["detect_periods"]))
    restart = int(restarts[n]["plant_step"])
    takeover = [g for g in faults if g["joint"] == j and g["handover_step"] is not None
                and g["handover_step"] >= restart]
    if not takeover:
        sys.exit("joint %d restarted at step %d: no hand-over" % (j, restart))
    jump = takeover[0]["handover_jump_nm"]
    if jump is None:  # the record is complete: both steps are in it
        sys.exit("joint %d: hand-over torque step unknown: %s" % (j, takeover[0]))
    if jump > bound:
        sys.exit("joint %d: hand-over torque step %.2f N·m > %.2f" % (j, jump, bound))
    lines.append("%d %.4f" % (f["lost_step"] - seen, jump))
print("\n".join(lines))
PY
) || fail "run $r: $out"
      while read -r dl jp; do
        detect+=("$dl")
        jumps+=("$jp")
      done <<< "$out"
      log "run $r: $kills kills detected, held, resumed; $(grep -c . "$tmp/run-$r/faults.csv") launcher actions"
    done
    "$py" - "${detect[*]}" "${jumps[*]}" << 'PY'
import statistics, sys
d = [int(x) for x in sys.argv[1].split()]
j = [float(x) for x in sys.argv[2].split()]
print("faults[kill_freerun]: %d kills: detected after the seen step: min %d median %g max %d "
      "periods; hand-over torque step: median %.3f max %.3f N·m"
      % (len(d), min(d), statistics.median(d), max(d), statistics.median(j), max(j)))
PY
    ;;
  kill_lockstep)
    domain=$1
    # UDP: see kill_freerun (over shared memory the restarted controller once never found the
    # others within the run).
    # 40 s (2·10^4 steps, a few seconds of lockstep): time for the restarted controller to rejoin.
    # It claims its joint 0.1 s or 1 s after its start (its discovery; 6 of 11 runs took ~1 s),
    # and with joint 1 lost the plant waits for joint 2 only: 6400 steps/s, so 10^4 steps (20 s)
    # ended 1.6 s after the start, once before the claim (1.2 s after the restart).
    sed -e 's/^duration_s: .*/duration_s: 40/' "$scen/fault-kill-restart.textproto" > "$tmp/kl.textproto"
    "$armloop" run --mode lockstep --profile udp --domain "$domain" "$tmp/kl.textproto" \
      --out "$tmp/run" --no-figures > "$tmp/run.out" 2>&1 || fail "run failed"
    grep -q "resumed from the checkpoint of step" "$tmp/run.out" || fail "controller 1 did not resume"
    check_run "$tmp/run"
    "$py" - "$tmp/run" << 'PY' || fail "lockstep loss"
import csv, json, math, sys
d = sys.argv[1]
kill = [a for a in csv.DictReader(open(d + "/faults.csv")) if a["action"] == "kill_controller"][0]
f = [f for f in json.load(open(d + "/summary.json"))["faults"] if f["joint"] == 1][0]
seen = int(kill["plant_step"])
# Lockstep: the plant waits for the step's command, so the loss is at the step after the last
# answered one, whatever the wall time (the lockstep timeout, 0.1 s here): detect_periods 1. When
# the controller's last answer falls is the launcher's race, not the bench's: it reads the plant's
# step (best effort, every 1 ms) and kills; the steps the controller answers meanwhile depend on
# the lockstep's speed (3000-4000 steps/s here: 1 ms is 3-4 steps; two steps were too few, once
# in four runs on a quiet machine). Bounded here by 10 ms of the run's own speed.
slack = max(2, math.ceil(0.010 * json.load(open(d + "/summary.json"))["timing"]["steps_per_second"]))
if not (seen <= f["lost_step"] <= seen + slack) or f["detect_periods"] != 1:
    sys.exit("killed at %d, lost at %d (%d periods; at most %d steps later allowed)"
             % (seen, f["lost_step"], f["detect_periods"], slack))
rows = list(csv.DictReader(open(d + "/record.csv")))
step = lambda r: round(float(r["t"]) / 0.002)
held = [float(r["u1"]) for r in rows if f["lost_step"] <= step(r) < f["lost_step"] + 200]
back = f["handover_step"]
if back is None or f["live_step"] is None:
    sys.exit("joint 1 not handed back: %s" % f)
held = held[: back - f["lost_step"]]
if len(set(held)) != 1:
    sys.exit("hold: torque not constant while held: %s" % sorted(set(held))[:5])
print("faults[kill_lockstep]: killed at step %d, lost at step %d, held at %.2f N·m, back at step "
      "%d (torque step %.3f N·m), live at %d"
      % (seen, f["lost_step"], held[0], back, f["handover_jump_nm"], f["live_step"]))
PY
    ;;
  restart_delays)
    domain=$1
    load=$2
    if [[ $load == 1 ]]; then
      # A background job on every core: two busy loops at nice 19 (load average 2 beside the
      # bench), for at most the case's length, killed by PID at the end. (At nice 0 they halve
      # every process of the bench: a 500 Hz free run then misses a quarter of its periods, which
      # the verdict reports as degraded, but which no fallback makes a controlled run.)
      for _ in 1 2; do
        nice -n 19 bash -c 'while (( SECONDS < 120 )); do :; done' &  # bounded by itself
        started+=("$!")
      done
    fi
    for delay in 0.1 0.3 0.5 1.0 2.0; do  # 0.3: the shipped demo itself
      # 8 s instead of the demo's 4.8: the hand-over must leave at least 1 s of record to judge
      # (ci-like, loaded: a restart of 0.1 s took 3.5 s to hand over, at step 2262 of 2400: the
      # controller's discovery under load, not its recovery).
      sed -e "s/restart_after_s: 0.3/restart_after_s: $delay/" -e "s/^duration_s: 4.8$/duration_s: 8/" \
        "$scen/fault-kill-restart.textproto" > "$tmp/delay-$delay.textproto"
      grep -q "restart_after_s: $delay" "$tmp/delay-$delay.textproto" || fail "no restart delay"
      grep -q "^duration_s: 8$" "$tmp/delay-$delay.textproto" || fail "no 8 s duration"
      rc=0
      "$armloop" run --mode freerun --profile udp --domain "$domain" "$tmp/delay-$delay.textproto" \
        --out "$tmp/run-$delay" --no-figures > "$tmp/run-$delay.out" 2>&1 || rc=$?
      [[ $rc -le 1 ]] || fail "restart after $delay s: exit $rc"
      out=$("$py" - "$tmp/run-$delay" "$rc" 2>&1 << 'PY'
import csv, json, sys
d, rc = sys.argv[1], int(sys.argv[2])
s = json.load(open(d + "/summary.json"))
v = s["verdict"]
if v["status"] == "diverged" or v["exit_code"] != rc:
    sys.exit("verdict %s (exit %d), the run exited %d: %s" % (v["status"], v["exit_code"], rc,
                                                               v["problems"]))
# Whatever else the verdict says: a loss it names (the load's late commands), or lost deadlines.
for p in v["problems"]:
    if " without a scripted fault" not in p and "missed deadlines" not in p:
        sys.exit("verdict %s: %s" % (v["status"], p))
rows = list(csv.DictReader(open(d + "/record.csv")))
kill = [f for f in s["faults"] if f["joint"] == 1 and f["scripted"]]
if not kill or kill[0]["handover_step"] is None:
    sys.exit("joint 1 not handed back: %s" % s["faults"])
h = kill[0]["handover_step"]
e = [float(r["q1"]) - float(r["qd1"]) for r in rows]
at, worst = abs(e[h]), max(abs(x) for x in e[h:])
# The ramp hands the joint from the fallback's torque to a PID facing the error the outage left:
# it overshoots by up to about two fifths of that error (measured 0-43 % in 16 hand-overs, the
# most after the shortest outages); never more than 50 % + 20 mrad.
if worst > 1.5 * at + 0.02:
    sys.exit("max error after the hand-over %.4f rad, %.4f at it" % (worst, at))
if (len(e) - h) * 0.002 < 1.0:
    sys.exit("the hand-over came %.2f s after the loss, %.2f s before the end: no second left to "
             "judge the recovery" % (0.002 * (h - kill[0]["lost_step"]), 0.002 * (len(e) - h)))
back = next((k for k in range(h, len(e)) if all(abs(x) <= 0.01 for x in e[k:k + 250])), None)
if back is None or (back - h) * 0.002 > 1.0:
    sys.exit("not back in the 0.01 rad band within 1 s of the hand-over (step %d): %s" % (h, back))
print("out %.2f s, error at the hand-over %.4f rad, max after %.4f, back in the band %.2f s "
      "later; verdict %s" % (0.002 * (h - kill[0]["lost_step"]), at, worst, 0.002 * (back - h),
                             v["status"]))
PY
      ) || fail "restart after $delay s: $out"
      log "load $load, restart after $delay s: $out"
    done
    ;;
  drop_window)
    domain=$1
    sed -e 's/^name: .*/name: "drop-window"/' \
      -e 's/^  script .*/  script { t_s: 1.0 joint: 2 drop_commands { duration_s: 0.2 } }/' \
      "$scen/fault-kill-restart.textproto" > "$tmp/drop.textproto"
    rc=0
    "$armloop" run --mode freerun --domain "$domain" "$tmp/drop.textproto" --out "$tmp/run" \
      --no-figures > "$tmp/run.out" 2>&1 || rc=$?
    rc=$(brief_losses_only "$tmp/run/summary.json" "$rc")
    [[ $rc -eq 0 ]] || fail "run failed (exit $rc)"
    check_run "$tmp/run"
    "$py" - "$tmp/run" << 'PY' || fail "drop window"
import json, sys
faults = json.load(open(sys.argv[1] + "/summary.json"))["faults"]
w = [f for f in faults if f["joint"] == 2 and 500 <= f["lost_step"] <= 505]
if not w:
    sys.exit("no loss of joint 2 at the window's start (step 500): %s" % faults)
f = w[0]
# Never back before the window ends (no dropped step's command exists); back with the first
# current command after it, which is at once when the controller keeps up (release: step 600) and
# later when it lags (under ASan: step 626 once): within 0.1 s.
if f["handover_step"] is None or not (600 <= f["handover_step"] < 650):
    sys.exit("joint 2 not back within 0.1 s of the window's end (step 600): %s" % f)
print("faults[drop_window]: joint 2 lost at step %d, back at %d, live at %s"
      % (f["lost_step"], f["handover_step"], f["live_step"]))
PY
    ;;
  plant_kill | supervisor_kill)
    domain=$1
    victim=armloop-plant
    [[ $case_name == supervisor_kill ]] && victim=armloop-supervi  # comm is 15 characters
    # 40 s free run: the plant notices the supervisor gone when its discovery lease (3 s) ends.
    scenario="$scen/payload.textproto"
    [[ $case_name == supervisor_kill ]] && scenario="$src/tests/supervisor/data/long-40s.textproto"
    # UDP, as the kill suites: over shared memory a killed process's readers stalled their
    # writers at every heartbeat until its lease ran out (docs/faults.md).
    "$armloop" run --mode freerun --profile udp --domain "$domain" "$scenario" --out "$tmp/run" \
      --no-figures > "$tmp/run.out" 2>&1 &
    launcher=$!
    started+=("$launcher")
    wait_running "$domain"
    pid=$(child_of "$launcher" "$victim") || fail "no $victim child"
    mapfile -t children < <(ps -o pid= --ppid "$launcher" | tr -d ' ')
    started+=("${children[@]}")
    kill -KILL "$pid"
    t0=$SECONDS
    rc=0
    wait "$launcher" || rc=$?
    elapsed=$((SECONDS - t0))
    [[ $rc -ne 0 ]] || fail "the launcher reported success after $victim was killed"
    for c in "${children[@]}"; do
      if kill -0 "$c" 2> /dev/null; then fail "child $c still running"; fi
    done
    # The launcher gives a child 8 s before it stops it: ending by themselves means sooner.
    [[ $elapsed -le 20 ]] || fail "took $elapsed s to end"
    if [[ $case_name == plant_kill ]]; then
      # The supervisor's own verdict (the controllers say "the plant vanished" too).
      grep -q "armloop-supervisor: verdict failed: plant vanished" "$tmp/run.out" \
        || fail "the supervisor did not report the plant vanished"
      steps=$(summary "$tmp/run/summary.json" "d['steps_recorded']")
      [[ $steps -gt 0 && $steps -lt 2400 ]] || fail "steps_recorded $steps"
      [[ $(summary "$tmp/run/summary.json" "d['complete']") == False ]] || fail "complete after a plant kill"
      log "plant killed: all ended in $elapsed s, $steps steps kept in the record"
    else
      grep -q "the supervisor vanished at step" "$tmp/run.out" \
        || fail "the plant did not end the run itself"
      # Restart: a new run on the same domain is not confused by what the old one left.
      "$armloop" run --mode lockstep --domain "$domain" "$scen/payload.textproto" --out "$tmp/again" \
        --no-figures > "$tmp/again.out" 2>&1 || fail "the next run failed"
      check_run "$tmp/again"
      log "supervisor killed: all ended in $elapsed s; the next run on domain $domain completed"
    fi
    ;;
  supervisor_kill_record)
    domain=$1
    [[ -n ${ARMLOOP_PRIVATE_SHM:-} ]] && log "in a private /dev/shm" \
      || log "in the host's /dev/shm: new files no live process uses are counted"
    # 40 s at 500 Hz: 20000 steps, about 11 s of lockstep here.
    scenario="$src/tests/supervisor/data/long-40s.textproto"
    steps=20000
    "$armloop" run --mode inprocess "$scenario" --out "$tmp/ip" \
      --no-figures > "$tmp/ip.out" 2>&1 || fail "the in-process run failed"
    # plant_step FILE: the step of the newest PlantState `armloop echo` printed (0 if none yet).
    plant_step() {
      tail -n 1 "$1" 2> /dev/null | awk '{ for (i = 1; i < NF; i++) if ($i == "step") { print $(i + 1) + 0; exit } }' \
        | grep -E '^[0-9]+$' || echo 0
    }
    for point in 20 50 80; do
      target=$((steps * point / 100))
      run="$tmp/kill-$point"
      before=$(shm_files)
      "$armloop" run --mode lockstep --profile default --domain "$domain" "$scenario" --out "$run" \
        --no-figures > "$run.out" 2>&1 &
      launcher=$!
      started+=("$launcher")
      # The plant's step as it goes (line-buffered: the newest line is the newest state seen).
      # stdbuf preloads its library before the sanitizers' runtime, which ASan refuses unless
      # told (it aborted at once: the run "ended before step 4000" under the asan preset).
      ASAN_OPTIONS="${ASAN_OPTIONS:-}:verify_asan_link_order=0" \
        stdbuf -oL "$armloop" echo plant_state --domain "$domain" --duration-s 90 \
        > "$tmp/steps-$point.txt" 2> /dev/null &
      watcher=$!
      started+=("$watcher")
      deadline=$((SECONDS + 120))  # about 2-8 s here; sanitizer builds step slower
      step=0 first_step=0 first_t=0
      while [[ $step -lt $target ]]; do
        [[ $SECONDS -lt $deadline ]] || fail "$point %: the plant did not reach step $target within 120 s (at $step)"
        kill -0 "$launcher" 2> /dev/null || fail "$point %: the run ended before step $target"
        sleep 0.02
        step=$(plant_step "$tmp/steps-$point.txt")
        if [[ $first_step -eq 0 && $step -gt 0 ]]; then
          first_step=$step
          first_t=$(date +%s.%N)
        fi
      done
      pid=$(child_of "$launcher" armloop-supervi) || fail "no supervisor child"  # comm: 15 chars
      mapfile -t children < <(ps -o pid= --ppid "$launcher" | tr -d ' ')
      started+=("${children[@]}")
      kill -KILL "$pid"
      kill_t=$(date +%s.%N)
      at_kill=$(plant_step "$tmp/steps-$point.txt")
      kill "$watcher" 2> /dev/null || true
      wait "$watcher" 2> /dev/null || true
      # The plant ends the run itself once the supervisor's lease is out (3 s); bounded.
      for _ in $(seq 1 300); do
        kill -0 "$launcher" 2> /dev/null || break
        sleep 0.1
      done
      kill -0 "$launcher" 2> /dev/null && fail "$point %: the launcher still runs 30 s after the kill"
      wait "$launcher" || true
      for c in "${children[@]}"; do
        if kill -0 "$c" 2> /dev/null; then fail "$point %: child $c still running"; fi
      done
      [[ -s $run/record.pb && ! -e $run/summary.json ]] || fail "$point %: no streamed record.pb, or a summary"
      # The plant's pace over the run so far: the steps 1 s of wall time before the kill is worth.
      per_s=$("$py" -c "import sys; a, b, s0, s1 = map(float, sys.argv[1:]); print(int((s1 - s0) / max(b - a, 1e-3)))" \
        "$first_t" "$kill_t" "$first_step" "$at_kill")
      need=$((at_kill - per_s))
      if [[ $point -eq 20 ]]; then
        # The next run into it is refused before anything starts, naming recover.
        rc=0
        "$armloop" run --mode lockstep --domain "$domain" "$scenario" --out "$run" --no-figures \
          > "$tmp/refused.out" 2>&1 || rc=$?
        [[ $rc -eq 2 ]] || fail "a run into the interrupted directory: exit $rc"
        grep -q "armloop recover" "$tmp/refused.out" || fail "no recover hint: $(cat "$tmp/refused.out")"
      fi
      rc=0
      "$armloop" recover "$run" > "$run.recover.out" 2>&1 || rc=$?
      [[ $rc -eq 1 ]] || fail "$point %: recover exit $rc: $(tail -3 "$run.recover.out")"
      [[ $(summary "$run/summary.json" "d['verdict']['status']") == interrupted ]] \
        || fail "$point %: verdict $(summary "$run/summary.json" "d['verdict']")"
      recovered=$(summary "$run/summary.json" "d['steps_recorded']")
      summary "$run/summary.json" "d['verdict']['problems'][0]" \
        | grep -q "^the supervisor stopped at step [0-9]*; recovered $recovered steps of $steps$" \
        || fail "$point %: problems: $(summary "$run/summary.json" "d['verdict']['problems']")"
      [[ $recovered -ge $need ]] \
        || fail "$point %: $recovered steps recovered, the plant was at $at_kill at the kill ($per_s steps/s): fewer than $need"
      # Every recovered step is the in-process run's, bit for bit (lockstep).
      "$armloop" diff "$run" "$tmp/ip" > "$run.diff.out" 2>&1 || true
      grep -q "^0 of $recovered common steps differ" "$run.diff.out" \
        || fail "$point %: the recovered steps differ from in-process: $(head -4 "$run.diff.out")"
      files=$(left "$before")
      [[ -z $files ]] || fail "$point %: shared-memory files left: $files"
      log "killed at $point % (plant at step $at_kill, $per_s steps/s): $recovered steps recovered ($((at_kill - recovered)) short), equal to in-process; no shared-memory file left"
    done
    # What recover refuses (exit 2, named): a run with its summary, a directory that is not a
    # run's, a record whose middle is overwritten (the byte offset named).
    refuse() {  # refuse DIR WORDS
      local rc=0
      "$armloop" recover "$1" > "$tmp/refuse.out" 2>&1 || rc=$?
      [[ $rc -eq 2 ]] || fail "recover $1: exit $rc"
      grep -q "$2" "$tmp/refuse.out" || fail "recover $1: $(cat "$tmp/refuse.out")"
    }
    refuse "$tmp/kill-20" "has its summary.json"
    mkdir -p "$tmp/empty"
    refuse "$tmp/empty" "not a run directory"
    mkdir -p "$tmp/corrupt"
    cp "$tmp/kill-50/record.pb" "$tmp/corrupt/"
    size=$(stat -c %s "$tmp/corrupt/record.pb")
    printf '\xff%.0s' $(seq 1 64) | dd of="$tmp/corrupt/record.pb" bs=1 seek=$((size / 2)) conv=notrunc status=none
    refuse "$tmp/corrupt" "record.pb: byte [0-9]*: "
    log "recover refuses a finished run, a directory without record.pb and a corrupt record (exit 2)"
    ;;
  plant_restart)
    domain=$1
    "$armloop" run --mode lockstep --domain "$domain" "$src/tests/supervisor/data/long-40s.textproto" \
      --out "$tmp/run" --no-figures > "$tmp/run.out" 2>&1 &
    launcher=$!
    started+=("$launcher")
    wait_running "$domain"
    rc=0
    timeout 60 "$plant" --domain "$domain" > "$tmp/second.out" 2>&1 || rc=$?
    [[ $rc -eq 1 ]] || fail "second plant: exit $rc: $(tail -3 "$tmp/second.out")"
    grep -q "cannot join a run mid-way" "$tmp/second.out" || fail "message: $(tail -3 "$tmp/second.out")"
    # The run completes. (Once in ci-like, 1 of 6 full-suite runs, controller 2 then did not answer
    # for the 5 s lockstep timeout and its joint was held to the end: the verdict says degraded,
    # naming it; counted here, a defect left open in docs/faults.md.)
    rc=0
    wait "$launcher" || rc=$?
    rc=$(brief_losses_only "$tmp/run/summary.json" "$rc")
    [[ $rc -eq 0 ]] || fail "the run failed after a second plant tried to join (exit $rc)"
    check_run "$tmp/run"
    log "a second plant refused: $(grep -o 'run [0-9]* is under way.*' "$tmp/second.out" | head -1)"
    ;;
  shm_clean)
    domain=$1
    [[ -n ${ARMLOOP_PRIVATE_SHM:-} ]] && log "in a private /dev/shm" \
      || log "in the host's /dev/shm: new files no live process uses are counted"
    # 1. The scripted kill (the README's fault demo, lockstep): controller 1 killed at 1 s and
    # started again 0.3 s later, by the launcher.
    before=$(shm_files)
    "$armloop" run --mode lockstep --profile default --domain "$domain" \
      "$scen/fault-kill-restart.textproto" --out "$tmp/scripted" --no-figures \
      > "$tmp/scripted.out" 2>&1 &
    launcher=$!
    started+=("$launcher")
    peak=0
    while kill -0 "$launcher" 2> /dev/null; do
      n=$(shm_files | wc -l)
      [[ $n -le $peak ]] || peak=$n
      sleep 0.2
    done
    wait "$launcher" || true  # its verdict is the fault suites' concern; here only what it leaves
    grep -q ",kill_controller,1," "$tmp/scripted/faults.csv" || fail "controller 1 was not killed"
    [[ $peak -gt 0 ]] || fail "no shared-memory file during the run: not over shared memory"
    files=$(left "$before")
    [[ -z $files ]] || fail "scripted kill: shared-memory files left: $files"
    log "scripted kill of controller 1: $peak Fast DDS files in /dev/shm during the run, none left"
    # 2. and 3. A controller, then the supervisor, killed by PID from outside mid-run.
    for victim in armloop-control armloop-supervi; do  # comm is 15 characters
      before=$(shm_files)
      "$armloop" run --mode lockstep --profile default --domain "$domain" \
        "$src/tests/supervisor/data/long-40s.textproto" --out "$tmp/$victim" --no-figures \
        > "$tmp/$victim.out" 2>&1 &
      launcher=$!
      started+=("$launcher")
      wait_running "$domain"
      pid=$(child_of "$launcher" "$victim") || fail "no $victim child"
      mapfile -t children < <(ps -o pid= --ppid "$launcher" | tr -d ' ')
      started+=("${children[@]}")
      during=$(shm_files | wc -l)
      [[ $during -gt 0 ]] || fail "no shared-memory file during the run: not over shared memory"
      kill -KILL "$pid"
      wait "$launcher" || true
      for c in "${children[@]}"; do
        if kill -0 "$c" 2> /dev/null; then fail "child $c still running"; fi
      done
      files=$(left "$before")
      [[ -z $files ]] || fail "$victim killed: shared-memory files left: $files"
      log "$victim (pid $pid) killed by SIGKILL: $during Fast DDS files in /dev/shm during the run, none left"
    done
    ;;
  *)
    fail "unknown case $case_name"
    ;;
esac
