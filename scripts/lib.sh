# Shared by scripts/*: paths and the build step. Source it; do not run it.
ARMLOOP_ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
export ARMLOOP_ROOT
JOBS=$(nproc 2>/dev/null || echo 2)

# armloop_build <preset> [target]: configure (once) and build the preset (all, or one target) into
# build/<preset>.
armloop_build() {
  local preset=$1
  local target=()
  [ -n "${2:-}" ] && target=(--target "$2")
  if [ ! -f "$ARMLOOP_ROOT/build/$preset/CMakeCache.txt" ]; then
    cmake --preset "$preset" -S "$ARMLOOP_ROOT" > /dev/null
  fi
  cmake --build --preset "$preset" "${target[@]}" -j "$JOBS" -- --no-print-directory 2>&1 |
    { grep -vE '^\[ *[0-9]+%\] (Building|Linking|Built|Generating)|^(Consolidate|Scanning)' || true; }
  return "${PIPESTATUS[0]}"
}
