"""scripts/bench's report: reads what the parts left in a scratch directory, prints one table
(min / median / max over the repetitions, the goal beside each figure) and writes results.json.

    bench_report.py SCRATCH RUNS QUICK RESULTS_JSON
"""
import csv
import glob
import json
import os
import platform
import re
import statistics
import sys

out, runs, quick, results_path = sys.argv[1], int(sys.argv[2]), sys.argv[3] == "1", sys.argv[4]


def load(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def spread(xs):
    xs = [x for x in xs if x is not None]
    if not xs:
        return None
    return {"min": min(xs), "median": statistics.median(xs), "max": max(xs), "n": len(xs)}


def med(s):
    return None if s is None else s["median"]


rows = []  # (part, figure, spread, unit, goal text, met: True/False/None)


def row(part, figure, s, unit, goal="", met=None):
    rows.append((part, figure, s, unit, goal, met))


# --- machine ------------------------------------------------------------------------------------
def cpu_model():
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def governor():
    try:
        return open("/sys/devices/system/cpu/cpu0/cpufreq/scaling_governor").read().strip()
    except OSError:
        return "none exposed (virtual machine)"


loads = {}
for line in open(os.path.join(out, "loads.txt")):
    name, value = line.rsplit(" ", 1)
    loads[name] = float(value)
machine = {
    "kernel": platform.release(),
    "cpu_model": cpu_model(),
    "cores": os.cpu_count(),
    "governor": governor(),
    "load_average_before": loads,
    "quick": quick,
    "repetitions": runs,
}
results = {"machine": machine}

# --- 1 in-process -------------------------------------------------------------------------------
ip = load(os.path.join(out, "ip.json")) or {"benchmarks": []}
by_name = {}
for b in ip["benchmarks"]:
    if b.get("run_type", "iteration") != "iteration":
        continue
    by_name.setdefault(b["run_name"] if "run_name" in b else b["name"], []).append(b)


def bench(name, key="real_time"):
    return spread([b.get(key) for b in by_name.get(name, [])])


plant_ns = bench("PlantStep")
ctrl_ns = bench("ControllerStep/0")
ctrl_norm_ns = bench("ControllerStep/1")
loop_ns = bench("ClosedLoopStep")
loop_allocs = bench("ClosedLoopStep", "allocs_per_step")
scen_ns = bench("PayloadScenario", "ns_per_step")
scen_rtf = bench("PayloadScenario", "realtime_factor")
scen_allocs = bench("PayloadScenario", "allocs_per_step")
row("1 in-process", "plant RK4 step", plant_ns, "ns")
row("1 in-process", "controller step (paper)", ctrl_ns, "ns")
row("1 in-process", "controller step (normalized)", ctrl_norm_ns, "ns")
row("1 in-process", "closed-loop step (2 joints)", loop_ns, "ns")
row("1 in-process", "payload scenario, per 2 ms step", scen_ns, "ns")
row("1 in-process", "real-time factor", scen_rtf, "x")
row("1 in-process", "heap allocations per step (steady state)", loop_allocs, "",
    "0", None if loop_allocs is None else loop_allocs["max"] == 0)
row("1 in-process", "  of which a whole run's setup, per step", scen_allocs, "")
results["inprocess"] = {
    "ns_per_step": med(scen_ns),
    "realtime_factor": med(scen_rtf),
    "allocations_per_step": med(loop_allocs),
    "run_allocations_per_step": med(scen_allocs),
    "plant_step_ns": med(plant_ns),
    "controller_step_ns": med(ctrl_ns),
    "closed_loop_step_ns": med(loop_ns),
}

# --- 2 lockstep ---------------------------------------------------------------------------------
results["lockstep"] = {}
for profile in ("default", "udp"):
    armloop, floors, ratios = [], [], []
    for i in range(1, runs + 1):
        s = load(os.path.join(out, "ls-%s-%d" % (profile, i), "summary.json"))
        before = load(os.path.join(out, "floor-%s-before-%d.json" % (profile, i)))
        after = load(os.path.join(out, "floor-%s-after-%d.json" % (profile, i)))
        a = s["timing"]["steps_per_second"] if s and s.get("complete") else None
        f = [x["steps_per_s"] for x in (before, after) if x]
        armloop.append(a)
        floors.extend(f)
        if a and f:
            ratios.append(a / statistics.mean(f))
    a, f, r = spread(armloop), spread(floors), spread(ratios)
    row("2 lockstep", "armloop steps/s (%s)" % profile, a, "1/s")
    row("2 lockstep", "floor steps/s (%s, plain Fast DDS)" % profile, f, "1/s")
    row("2 lockstep", "ratio armloop / floor (%s)" % profile, r, "", ">= 0.9",
        None if r is None else r["median"] >= 0.9)
    entry = {"armloop_steps_per_s": med(a), "floor_steps_per_s": med(f), "ratio": med(r)}
    results["lockstep"][profile] = entry
    if profile == "default":
        results["lockstep"].update(entry)
# Where the gap comes from (default profile): the floor with a fourth process that takes every
# sample (as armloop's recorder does), and the floor with a waiting thread instead of listeners.
for name, label in (("recorder", "floor + a recorder process (default)"),
                    ("waitset", "floor, a thread waits instead of listeners (default)")):
    v = spread([x["steps_per_s"] if x else None for x in
                (load(os.path.join(out, "floor-%s-%d.json" % (name, i)))
                 for i in range(1, runs + 1))])
    row("2 lockstep", label, v, "1/s")
    results["lockstep"]["floor_with_%s_steps_per_s" % name] = med(v)
    if v and results["lockstep"].get("armloop_steps_per_s"):
        results["lockstep"]["ratio_vs_floor_with_%s" % name] = (
            results["lockstep"]["armloop_steps_per_s"] / v["median"])
rtt, per_s = [], []
try:
    for line in open(os.path.join(out, "ddsperf.out")):
        m = re.search(r"size \d+ mean [\d.]+us min [\d.]+us 50% ([\d.]+)us .* cnt (\d+)", line)
        if m:
            rtt.append(float(m.group(1)))
            per_s.append(float(m.group(2)))
except OSError:
    pass
ddsperf_rtt, ddsperf_rate = spread(rtt), spread(per_s)
row("2 lockstep", "Cyclone ddsperf ping/pong round trip p50", ddsperf_rtt, "us")
row("2 lockstep", "Cyclone ddsperf round trips/s (1 peer)", ddsperf_rate, "1/s")
results["lockstep"]["ddsperf_roundtrip_p50_us"] = med(ddsperf_rtt)
results["lockstep"]["ddsperf_roundtrips_per_s"] = med(ddsperf_rate)

# --- 3 free-run ---------------------------------------------------------------------------------
results["freerun"] = {}
for path in sorted(glob.glob(os.path.join(out, "os-*.json"))):
    policy, load_kind = os.path.basename(path)[3:-5].split("-")
    osf = load(path)
    s = load(os.path.join(out, "fr-%s-%s" % (policy, load_kind), "summary.json"))
    key = "%s/%s" % (policy, load_kind)
    t = s["timing"] if s else None
    j99 = t["jitter_us"]["p99"] if t else None
    miss = t["missed_deadlines"] if t else None
    os_j99 = osf["jitter_us"]["p99"] if osf else None
    os_miss = osf["missed_deadlines"] if osf else None
    one = lambda x: spread([x])
    row("3 free-run", "jitter p99 (%s)" % key, one(j99), "us",
        "<= 1.2 x OS floor %s" % ("%.0f" % os_j99 if os_j99 is not None else "?"),
        None if j99 is None or os_j99 is None else j99 <= 1.2 * os_j99)
    row("3 free-run", "missed deadlines (%s)" % key, one(miss), "",
        "<= 1.2 x OS floor %s" % os_miss,
        None if miss is None or os_miss is None else miss <= 1.2 * os_miss + 0.5)
    if t:
        lat = t["latency_us"]
        row("3 free-run", "latency p50/p99/p99.9/max (%s)" % key,
            one(lat["p99"]), "us (p99)",
            "p50 %.0f, p99.9 %.0f, max %.0f" % (lat["p50"], lat["p999"], lat["max"]))
        row("3 free-run", "samples lost (%s)" % key, one(s["samples_lost"]), "")
    results["freerun"][key] = {
        "jitter_us": t["jitter_us"] if t else None,
        "latency_us": t["latency_us"] if t else None,
        "missed_deadlines": miss,
        "samples_lost": s["samples_lost"] if s else None,
        "os_floor_jitter_us": osf["jitter_us"] if osf else None,
        "os_floor_missed": os_miss,
    }
quiet = results["freerun"].get("other/quiet", {})
results["freerun"].update({
    "jitter_us": {"p99": (quiet.get("jitter_us") or {}).get("p99")},
    "latency_us": {"p99": (quiet.get("latency_us") or {}).get("p99")},
    "missed_deadlines": quiet.get("missed_deadlines"),
    "os_floor_jitter_us": {"p99": (quiet.get("os_floor_jitter_us") or {}).get("p99")},
    "os_floor_missed": quiet.get("os_floor_missed"),
})

# --- 4 start-up and detection -------------------------------------------------------------------
firsts = []
for d in glob.glob(os.path.join(out, "ls-*")) + glob.glob(os.path.join(out, "fr-*")):
    s = load(os.path.join(d, "summary.json"))
    if s and s["timing"].get("first_step_s") is not None:
        firsts.append(s["timing"]["first_step_s"])
first = spread(firsts)
row("4 start-up", "launch -> first step", first, "s", "<= 1 s",
    None if first is None else first["median"] <= 1.0)
kill = load(os.path.join(out, "kill", "summary.json"))
periods = spread([f["detect_periods"] for f in kill["faults"] if f["scripted"]] if kill else [])
row("4 detection", "controller killed -> lost (free-run)", periods, "periods", "<= 3",
    None if periods is None else periods["max"] <= 3)
results["startup"] = {"first_step_s": med(first)}
results["detection"] = {"periods": med(periods)}

# --- 5 footprint --------------------------------------------------------------------------------
# --realtime runs (fr-fifo-*) lock every mapped page (mlockall), thread stacks included: their
# resident size is the locked footprint, shown apart from the goal's.
rss, locked = {}, {}
for path in glob.glob(os.path.join(out, "*", "processes.csv")):
    into = locked if os.path.basename(os.path.dirname(path)).startswith("fr-fifo-") else rss
    for r in csv.DictReader(open(path)):
        name = re.sub(r" \d+$", "", r["name"])
        into.setdefault(name, []).append(float(r["peak_rss_mb"]))
for name in sorted(rss):
    s = spread(rss[name])
    row("5 footprint", "peak RSS " + name, s, "MB", "<= 30 MB", s["max"] <= 30)
for name in sorted(locked):
    row("5 footprint", "  locked with --realtime: " + name, spread(locked[name]), "MB")
all_rss = [x for xs in rss.values() for x in xs]
results["rss_mb"] = {"max": max(all_rss) if all_rss else None,
                     "per_process": {k: max(v) for k, v in rss.items()},
                     "locked_realtime": {k: max(v) for k, v in locked.items()}}

# --- 6 scale ------------------------------------------------------------------------------------
def sweep_wall(w):
    try:
        m = re.search(r"(\d+) runs in ([\d.]+) s", open(os.path.join(out, "sweep-%d.txt" % w)).read())
        return float(m.group(2)) if m else None
    except OSError:
        return None


w1, w2 = sweep_wall(1), sweep_wall(2)
speedup = w1 / w2 if w1 and w2 else None
row("6 scale", "8 in-process runs, 1 worker", spread([w1]), "s")
row("6 scale", "8 in-process runs, 2 workers: speed-up", spread([speedup]), "x", ">= 1.8",
    None if speedup is None else speedup >= 1.8)
results["sweep"] = {"wall_1_worker_s": w1, "wall_2_workers_s": w2, "speedup_2_workers": speedup}
scale = {}
base = floor_base = None
for s, n in (("payload-fixed_pid-w10", 2), ("arm3-payload-fixed_pid", 3),
             ("arm6-payload-fixed_pid", 6)):
    ipr = [load(os.path.join(out, "n-%s-ip%d" % (s, i), "summary.json")) for i in range(1, runs + 1)]
    lsr = [load(os.path.join(out, "n-%s-ls%d" % (s, i), "summary.json")) for i in range(1, runs + 1)]
    ns = spread([1e9 / x["timing"]["steps_per_second"] for x in ipr if x])
    sps = spread([x["timing"]["steps_per_second"] for x in lsr if x])
    if n == 2:
        base = med(sps)
    row("6 scale", "n = %d: in-process ns/step" % n, ns, "ns")
    vs = None if base is None or sps is None else sps["median"] / base
    row("6 scale", "n = %d: lockstep steps/s" % n, sps, "1/s",
        "" if n == 2 else ">= 0.5 x n = 2 (%.2f)" % vs if vs else "",
        None if n == 2 or vs is None else vs >= 0.5)
    fl = spread([x["steps_per_s"] if x else None for x in
                 (load(os.path.join(out, "floor-n%d-%d.json" % (n, i))) for i in range(1, runs + 1))])
    if n == 2:
        floor_base = med(fl)
    fvs = None if not floor_base or fl is None else fl["median"] / floor_base
    row("6 scale", "n = %d: middleware floor steps/s" % n, fl, "1/s",
        "" if n == 2 or fvs is None else "(%.2f x its n = 2)" % fvs)
    scale[str(n)] = {"inprocess_ns_per_step": med(ns), "lockstep_steps_per_s": med(sps),
                     "floor_steps_per_s": med(fl), "floor_vs_n2": fvs, "armloop_vs_n2": vs}
results["scale_joints"] = scale
dyn = load(os.path.join(out, "dyn.json"))
if dyn:
    b = {x["name"]: x["real_time"] for x in dyn["benchmarks"]}
    results["dynamics_ns"] = {
        str(n): {"closed_form": b.get("ClosedFormAcceleration/%d" % n),
                 "kdl": b.get("KdlAcceleration/%d" % n), "rk4_step": b.get("Rk4Step/%d" % n)}
        for n in (2, 3, 6)}
    for n in (2, 3, 6):
        d = results["dynamics_ns"][str(n)]
        if d["closed_form"] and d["kdl"]:
            row("6 scale", "n = %d: q'' closed form vs KDL" % n, spread([d["closed_form"]]), "ns",
                "KDL %.0f ns (%.1fx)" % (d["kdl"], d["kdl"] / d["closed_form"]))

# --- print and write ----------------------------------------------------------------------------
print("machine: %s, %d cores, kernel %s, governor %s; load before each part: %s%s"
      % (machine["cpu_model"], machine["cores"], machine["kernel"], machine["governor"],
         ", ".join("%s %.2f" % (k.split(" ", 1)[1], v) for k, v in loads.items()),
         "; QUICK (one brief repetition: not figures to quote)" if quick else ""))
print("%-14s %-44s %12s %12s %12s %-9s %s" % ("part", "figure", "min", "median", "max", "unit", "goal"))


def fmt(x):
    if x is None:
        return "-"
    if abs(x) >= 100:
        return "%.0f" % x
    if abs(x) >= 1:
        return "%.2f" % x
    return "%.3g" % x


for part_name, figure, s, unit, goal, met in rows:
    mark = "" if met is None else (" met" if met else " MISSED")
    if s is None:
        print("%-14s %-44s %12s %12s %12s %-9s %s%s" % (part_name, figure, "-", "n/a", "-", unit,
                                                          goal, mark))
    else:
        print("%-14s %-44s %12s %12s %12s %-9s %s%s" % (part_name, figure, fmt(s["min"]),
                                                          fmt(s["median"]), fmt(s["max"]), unit,
                                                          goal, mark))
results["table"] = [{"part": p, "figure": f, "spread": s, "unit": u, "goal": g, "met": m}
                    for p, f, s, u, g, m in rows]
with open(results_path, "w") as f:
    json.dump(results, f, indent=2)
print("results: %s" % results_path)
