"""What a Cyclone DDS reader (tests/interop/cyclone_peer.c) received on armloop's topics, compared
field by field with the run's record (record.csv, events.csv, summary.json) and scenario file.

    compare_cyclone.py PEER_DIR RUN_DIR SCENARIO_FILE

Doubles are compared exactly (both sides print %.17g). A topic's samples may start late (an
outside reader is matched when discovery gets to it, not before the run), so every sample
received must agree, and each topic must have received at least what is stated below. Prints a
per-topic table; exits 1 naming the first disagreement.
"""
import csv
import json
import math
import sys

peer, run, scenario_path = sys.argv[1:4]
rows = list(csv.DictReader(open(run + "/record.csv")))
summary = json.load(open(run + "/summary.json"))
n_joints = len(summary["joints"])
N = len(rows)
problems = []
table = []


def same(a, b):
    a, b = float(a), float(b)
    return a == b or (math.isnan(a) and math.isnan(b))


def col(k, name, j):
    return rows[k]["%s%d" % (name, j)] if name != "k1_" else rows[k]["k1_%d" % j]


def read(topic):
    try:
        return list(csv.reader(open("%s/%s.csv" % (peer, topic))))
    except FileNotFoundError:
        return []


def check(topic, samples, compared, minimum, bad):
    table.append((topic, len(samples), compared, minimum))
    if len(samples) < minimum:
        problems.append("%s: %d samples, expected at least %d" % (topic, len(samples), minimum))
    if bad:
        problems.append("%s: %s" % (topic, bad[0]))


# PlantState: q_true, q measured, torque_prev (= u of the step before), payload, every step.
bad = []
states = read("plant_state")
for s in states:
    k, n = int(s[0]), int(s[1])
    if n != n_joints:
        bad.append("step %d: joint_count %d" % (k, n))
        continue
    for j in range(1, n + 1):
        q_true, q_meas, tau_prev = s[2 + 3 * (j - 1): 5 + 3 * (j - 1)]
        if k < N and not (same(q_true, rows[k]["q%d" % j]) and same(q_meas, rows[k]["qmeas%d" % j])):
            bad.append("step %d joint %d: q %s/%s, record %s/%s" % (k, j, q_true, q_meas,
                                                                    rows[k]["q%d" % j], rows[k]["qmeas%d" % j]))
        if k >= 1 and not same(tau_prev, rows[k - 1]["u%d" % j]):
            bad.append("step %d joint %d: torque_prev %s, record u(k-1) %s" % (k, j, tau_prev, rows[k - 1]["u%d" % j]))
    if k < N and not same(s[-1], rows[k]["payload_kg"]):
        bad.append("step %d: payload %s, record %s" % (k, s[-1], rows[k]["payload_kg"]))
# An outside reader that lags more than the writer keeps (500 samples) loses the oldest: by design
# (docs/interfaces.md, "No reader can block the loop"); what it got must agree.
check("armloop/plant_state", states, "step, q_true, q, torque_prev, payload_mass", N // 2, bad)

# JointState: q measured, torque applied over the step before.
bad = []
js = read("joint_state")
for s in js:
    j, k = int(s[0]), int(s[1])
    if k < N and not same(s[2], rows[k]["qmeas%d" % j]):
        bad.append("joint %d step %d: q %s, record %s" % (j, k, s[2], rows[k]["qmeas%d" % j]))
    if k >= 1 and not same(s[4], rows[k - 1]["u%d" % j]):
        bad.append("joint %d step %d: torque_applied %s, record %s" % (j, k, s[4], rows[k - 1]["u%d" % j]))
check("armloop/joint_state", js, "joint, step, q, torque_applied", n_joints * N // 2, bad)

# JointCommand: the owners' torque and diagnostics (another writer's, e.g. our own, is skipped:
# its controller_run_id is not in the file, so it is told apart by joint and torque 1.0 at a
# step whose record says otherwise: counted, not compared).
bad = []
cmds = read("joint_command")
own = 0
for s in cmds:
    j, k = int(s[0]), int(s[1])
    if k >= N:
        continue
    if same(s[2], rows[k]["u%d" % j]) and same(s[3], rows[k]["qhat%d" % j]) \
            and same(s[4], rows[k]["k1_%d" % j]) and same(s[5], rows[k]["eu%d" % j]):
        own += 1
    elif s[2] != "1":
        bad.append("joint %d step %d: torque %s q_hat %s k1 %s e_u %s, record %s %s %s %s" % (
            j, k, s[2], s[3], s[4], s[5], rows[k]["u%d" % j], rows[k]["qhat%d" % j],
            rows[k]["k1_%d" % j], rows[k]["eu%d" % j]))
check("armloop/joint_command", cmds, "joint, step, torque, q_hat_next, k1, command_error", N // 2, bad)
table[-1] = table[-1] + ("%d the controllers'" % own,)

# ScenarioEvent: the payload events of events.csv at their steps, an owner per joint, start, stop.
bad = []
ev = read("events")
kinds = [int(e[0]) for e in ev]
payload = [(int(e[1]), float(e[2])) for e in ev if int(e[0]) == 1]
rec_payload = [(int(r["step"]), float(r["value"])) for r in csv.DictReader(open(run + "/events.csv"))
               if r["kind"] == "payload"]
if payload != rec_payload:
    bad.append("payload events %s, events.csv %s" % (payload, rec_payload))
if sorted(int(e[3]) for e in ev if int(e[0]) == 5) != list(range(1, n_joints + 1)):
    bad.append("owner events for joints %s" % [e[3] for e in ev if int(e[0]) == 5])
if kinds.count(2) != 1 or kinds.count(3) != 1:
    bad.append("run start/stop events: %s" % kinds)
check("armloop/events", ev, "kind, effective_step, value, joint", 2 + n_joints + len(rec_payload), bad)

# RunScenario: the scenario file's text, byte for byte.
bad = []
sc = read("scenario")
text = open(scenario_path).read()
if sc and open(peer + "/scenario_text.textproto").read() != text:
    bad.append("scenario_text differs from %s" % scenario_path)
if sc and sc[0][1] != "lockstep":
    bad.append("mode %s" % sc[0][1])
check("armloop/scenario", sc, "mode, scenario_text", 1, bad)

# ParticipantStatus: every process seen, each done at the end.
bad = []
st = read("status")
last = {}
for s in st:
    last[s[0]] = int(s[1])
for who in ["plant", "supervisor"] + ["controller-%d" % j for j in range(1, n_joints + 1)]:
    if last.get(who) != 3:
        bad.append("%s: last state %s, expected 3 (DONE)" % (who, last.get(who)))
check("armloop/status", st, "participant, state", n_joints + 2, bad)

# JointCheckpoint (and the supervisor's store): each joint's, of the controller the summary names.
for topic in ("checkpoint", "checkpoint_store"):
    bad = []
    cp = read(topic)
    for s in cp:
        j = int(s[0])
        if s[2] != summary["joints"][j - 1]["controller"]:
            bad.append("joint %d: controller %s, summary %s" % (j, s[2], summary["joints"][j - 1]["controller"]))
    check("armloop/" + topic, cp, "joint, step, controller, state length", n_joints, bad)

# LoopStatistics: the plant's whole-run statistics count every step.
bad = []
ls = read("loop_statistics")
run_stats = [s for s in ls if s[0] == "plant-run"]
if not run_stats or int(run_stats[-1][1]) != N:
    bad.append("plant-run steps %s, record %d" % ([s[1] for s in run_stats], N))
elif int(run_stats[-1][2]) != summary["rejected"]["foreign_writer"]:
    bad.append("rejected_foreign_writer %s, summary %d" % (run_stats[-1][2], summary["rejected"]["foreign_writer"]))
check("armloop/loop_statistics", ls, "participant, steps, rejected_foreign_writer", 1, bad)

# RecorderProgress: the recorder's newest state, never ahead of the run, never going back.
bad = []
rp = read("recorder_progress")
steps = [int(s[1]) for s in rp]
if steps != sorted(steps) or (steps and steps[-1] > N):
    bad.append("steps %s" % steps[:10])
check("armloop/recorder_progress", rp, "step (monotone, <= N)", 1, bad)

print("| topic | samples | fields compared | at least |")
print("| --- | --- | --- | --- |")
for t in table:
    print("| %s | %d | %s | %d |%s" % (t[0], t[1], t[2], t[3], (" " + t[4]) if len(t) > 4 else ""))
if problems:
    print("\n".join(problems), file=sys.stderr)
    sys.exit(1)
