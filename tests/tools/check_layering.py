#!/usr/bin/python3
"""The dependency rules of docs/architecture.md ("The map"), checked on the code itself.

Includes: every #include "folder/..." of every project C++ file (git ls-files) must name a
folder that the file's own folder may depend on. Links: the link graph CMake itself produces
(cmake --graphviz on a fresh configure of the tree) must give no service target a path to a
supervisor target, no plant target a path to a controller target, and the run contract a path
to neither.

usage: check_layering.py SOURCE_DIR [DOT_FILE]   (without DOT_FILE, only the includes)
"""
import re
import subprocess
import sys
from pathlib import Path

# folder -> the folders its files may include (itself always).
MAY_INCLUDE = {
    "common": {"idl"},
    "idl": set(),
    "plant_service": {"common", "idl", "run_contract"},
    "run_contract": {"common", "idl", "plant_service"},
    "controller_service": {"common", "idl", "run_contract", "plant_service"},
    "supervisor": {"common", "idl", "run_contract", "plant_service", "controller_service"},
}
# run_contract may use only the arm's description from plant_service (pure, no node).
RUN_CONTRACT_PLANT_HEADERS = {"plant_service/arm_params.h", "plant_service/arm_dynamics.h"}
# plant_service's pure core (target plant_core), below run_contract, which links it: its files may
# include nothing of run_contract (that would be a cycle).
PLANT_CORE_FILES = {f"{name}.{ext}" for name in ("arm_params", "arm_dynamics", "plant", "sensor",
                                                  "command_gate", "safe_hold")
                    for ext in ("h", "cc")}
# What controller_service may use of plant_service: the arm's model (computed torque), no more.
CONTROLLER_PLANT_HEADERS = RUN_CONTRACT_PLANT_HEADERS

# Targets by owner: a target of one group must not reach (link, transitively) a target of the
# groups listed for it.
SERVICE_TARGETS = re.compile(r"^(plant_core|plant_config|plant_loop|plant_replay|plant_node|"
                             r"armloop-plant|armloop-plant-sim|controller_core|controller_config|"
                             r"controller_node|armloop-controller|run_contract|run_contract_dds|"
                             r"common|cli|input_file|dds_runtime|dds_types|proto_types)$")
SUPERVISOR_TARGETS = re.compile(r"^(supervisor_\w+|armloop|armloop-supervisor)$")
PLANT_TARGETS = re.compile(r"^(plant_\w+|armloop-plant(-sim)?)$")
CONTROLLER_TARGETS = re.compile(r"^(controller_\w+|armloop-controller)$")
CONTRACT_TARGETS = re.compile(r"^run_contract(_dds)?$")
NODE_TARGETS = re.compile(r"^(plant_node|controller_node|plant_config|armloop-\w+)$")

INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)


def include_problems(root: Path):
    files = subprocess.run(["git", "-C", str(root), "ls-files", "--cached", "--others",
                            "--exclude-standard", "*.h", "*.cc"],
                           check=True, capture_output=True, text=True).stdout.split()
    problems = []
    checked = 0
    for rel in files:
        folder = rel.split("/", 1)[0]
        if folder not in MAY_INCLUDE or not (root / rel).is_file():
            continue  # tests/ may use anything below it
        checked += 1
        text = (root / rel).read_text(encoding="utf-8", errors="replace")
        for inc in INCLUDE.findall(text):
            target = inc.split("/", 1)[0]
            if "/" not in inc or target == folder:
                continue
            if target not in MAY_INCLUDE:
                continue  # a system or generated header
            if target not in MAY_INCLUDE[folder]:
                problems.append(f"{rel}: includes {inc} ({folder}/ may not depend on {target}/)")
            elif folder == "run_contract" and target == "plant_service" \
                    and inc not in RUN_CONTRACT_PLANT_HEADERS:
                problems.append(f"{rel}: includes {inc} (the run contract may use only the arm's "
                                f"description from plant_service/: {sorted(RUN_CONTRACT_PLANT_HEADERS)})")
            elif folder == "plant_service" and target == "run_contract" \
                    and Path(rel).name in PLANT_CORE_FILES:
                problems.append(f"{rel}: includes {inc} (the plant's core is below the run "
                                "contract)")
            elif folder == "controller_service" and target == "plant_service" \
                    and inc not in CONTROLLER_PLANT_HEADERS:
                problems.append(f"{rel}: includes {inc} (a controller may use only the arm's model "
                                f"from plant_service/: {sorted(CONTROLLER_PLANT_HEADERS)})")
    return checked, problems


def link_problems(dot: Path):
    names, edges = {}, {}
    for line in dot.read_text().splitlines():
        m = re.match(r'\s*"(node\d+)"\s*\[\s*label\s*=\s*"([^"]+)"', line)
        if m:
            names[m.group(1)] = m.group(2).split("\\n")[0]
            continue
        m = re.match(r'\s*"(node\d+)"\s*->\s*"(node\d+)"', line)
        if m:
            edges.setdefault(m.group(1), set()).add(m.group(2))
    if not names:
        return 0, [f"{dot}: no targets read"]

    def reach(node):
        seen, todo = set(), [node]
        while todo:
            for nxt in edges.get(todo.pop(), ()):
                if nxt not in seen:
                    seen.add(nxt)
                    todo.append(nxt)
        return {names[n] for n in seen if n in names}

    problems = []
    checked = 0
    for node, name in names.items():
        if not SERVICE_TARGETS.match(name):
            continue
        checked += 1
        reached = reach(node)
        for other in sorted(reached):
            if SUPERVISOR_TARGETS.match(other):
                problems.append(f"target {name} links {other} (a service never links the supervisor)")
            if PLANT_TARGETS.match(name) and CONTROLLER_TARGETS.match(other):
                problems.append(f"target {name} links {other} (the plant knows no controllers)")
            if CONTRACT_TARGETS.match(name) and (CONTROLLER_TARGETS.match(other)
                                                 or NODE_TARGETS.match(other)):
                problems.append(f"target {name} links {other} (the run contract is below every "
                                "service)")
    return checked, problems


def main():
    root = Path(sys.argv[1])
    checked, problems = include_problems(root)
    print(f"includes: {checked} files checked, {len(problems)} breaking the rules")
    if checked == 0:
        problems.append(f"{root}: no source file found (wrong SOURCE_DIR?)")
    if len(sys.argv) > 2:
        targets, link = link_problems(Path(sys.argv[2]))
        print(f"links: {targets} service targets checked, {len(link)} breaking the rules")
        if targets < 10:
            link.append(f"{sys.argv[2]}: only {targets} service targets found (renamed targets?)")
        problems += link
    for p in problems:
        print("  " + p)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
