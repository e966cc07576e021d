#!/usr/bin/env bash
# cmake --install the built tree into a temporary prefix, then configure, build and run a tiny
# consumer project that uses find_package(armloop); and the Python package from the prefix, as
# Debian's python3 finds it there (docs/python.md), running an installed scenario in-process.
set -euo pipefail
build=$1
consumer=$2
python=${3:-ON}  # OFF: the build has no Python module (ARMLOOP_BUILD_PYTHON=OFF, sanitizers)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/prefix" > "$tmp/install.log"
cmake -S "$consumer" -B "$tmp/build" -DCMAKE_PREFIX_PATH="$tmp/prefix" -DCMAKE_BUILD_TYPE=Release \
  > "$tmp/configure.log" || { cat "$tmp/configure.log"; exit 1; }
cmake --build "$tmp/build" -j2 > "$tmp/build.log" || { cat "$tmp/build.log"; exit 1; }
"$tmp/build/armloop_consumer"

if [[ $python == OFF ]]; then
  echo "install_consumer: this build has no Python module (ARMLOOP_BUILD_PYTHON=OFF)"
  exit 0
fi
site="$tmp/prefix/lib/python3.$(/usr/bin/python3 -c 'import sys; print(sys.version_info[1])')/dist-packages"
scenario="$(cd "$consumer/../../.." && pwd)/supervisor/scenarios/payload.textproto"
PYTHONPATH="$site" /usr/bin/python3 - "$tmp/prefix" "$scenario" << 'PY'
import os, sys
import armloop
prefix = sys.argv[1]
assert armloop.__file__.startswith(prefix), armloop.__file__
assert armloop.launcher_path() == os.path.join(prefix, "bin", "armloop"), armloop.launcher_path()
assert os.access(armloop.launcher_path(), os.X_OK)
run = armloop.run(sys.argv[2])
assert run.verdict.status == "ok" and len(run.record) == 2400, run
print("installed Python package:", armloop.__file__, run)
PY
