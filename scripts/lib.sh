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
  # Progress on stderr (the callers' stdout stays theirs): a line per tenth of the build with the
  # time so far, and the time at the end; the compiler's own lines (warnings, errors) as they come.
  # The 6-minute first build of scripts/demo printed nothing at all (issue 21).
  local start=$SECONDS
  cmake --build --preset "$preset" "${target[@]}" -j "$JOBS" -- --no-print-directory 2>&1 |
    {
      local last=-1 line pct
      while IFS= read -r line; do
        if [[ $line =~ ^\[\ *([0-9]+)%\]\ (Building|Linking|Built|Generating) ]]; then
          pct=${BASH_REMATCH[1]}
          if ((pct / 10 > last)); then
            last=$((pct / 10))
            printf 'build (%s): %3d%%  %4d s\n' "$preset" "$pct" $((SECONDS - start)) >&2
          fi
        elif [[ ! $line =~ ^(Consolidate|Scanning) ]]; then
          printf '%s\n' "$line" >&2
        fi
      done
    }
  local rc=${PIPESTATUS[0]}
  echo "build ($preset): $([ "$rc" -eq 0 ] && echo done || echo FAILED) in $((SECONDS - start)) s" >&2
  return "$rc"
}
