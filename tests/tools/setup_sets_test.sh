#!/usr/bin/env bash
# scripts/setup's package sets (issue 21: the demo installed the container engines, tcpdump,
# stress-ng and Cyclone's tools to run a demo of a few seconds). The demo's set builds the tree
# and draws figures, and holds none of the test-only tools; the full set holds all of the demo's.
# Reads the lists only (--list installs nothing).
#   setup_sets_test.sh SOURCE_DIR
set -euo pipefail
setup="$1/scripts/setup"
fail() { echo "setup_sets: FAIL: $*" >&2; exit 1; }
demo=$(bash "$setup" --for demo --list)
all=$(bash "$setup" --list)
for p in cmake g++ libfastrtps-dev fastddsgen libprotobuf-dev libgtest-dev cyclonedds-dev pybind11-dev python3-dev \
    python3-matplotlib; do
  grep -qx -- "$p" <<< "$demo" || fail "the demo's set lacks $p"
done
for p in docker.io podman tcpdump stress-ng cyclonedds-tools linux-perf debootstrap python3-pytest python3-pandas; do
  if grep -qx -- "$p" <<< "$demo"; then fail "the demo's set installs $p"; fi
  grep -qx -- "$p" <<< "$all" || fail "the full set lacks $p"
done
while read -r p; do
  grep -qx -- "$p" <<< "$all" || fail "$p is in the demo's set, not in the full one"
done <<< "$demo"
rc=0
bash "$setup" --for nope > /dev/null 2>&1 || rc=$?
[[ $rc -eq 2 ]] || fail "--for nope: exit $rc"
echo "setup_sets: demo $(wc -l <<< "$demo") packages, all $(wc -l <<< "$all")"
