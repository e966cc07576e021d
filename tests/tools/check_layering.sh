#!/usr/bin/env bash
# The dependency rules (docs/architecture.md, "The map"): includes from the sources, links from
# the graph CMake itself builds for a fresh configure of the tree (no build).
set -euo pipefail
root=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cmake -S "$root" -B "$tmp/build" -DARMLOOP_BUILD_TESTS=OFF --graphviz="$tmp/deps.dot" > "$tmp/cmake.log" 2>&1 \
  || { cat "$tmp/cmake.log"; echo "cmake configure failed"; exit 1; }
/usr/bin/python3 "$(dirname "$0")/check_layering.py" "$root" "$tmp/deps.dot"
