#!/usr/bin/env bash
# Fails when a C++ file of the project is not formatted per .clang-format (Debian's clang-format).
set -euo pipefail
root=$1
cd "$root"
fmt=$(command -v clang-format || command -v clang-format-14 || true)
[ -n "$fmt" ] || { echo "clang-format not found (scripts/setup installs it)"; exit 1; }
mapfile -t files < <(git ls-files --cached --others --exclude-standard '*.h' '*.cc' '*.cpp' 2>/dev/null || find . -name '*.h' -o -name '*.cc')
[ ${#files[@]} -gt 0 ] || { echo "no C++ files"; exit 1; }
bad=0
for f in "${files[@]}"; do
  [ -f "$f" ] || continue
  if ! "$fmt" --style=file --dry-run --Werror "$f" > /dev/null 2>&1; then
    echo "not formatted: $f   (fix: $fmt -i $f)"
    bad=$((bad + 1))
  fi
done
echo "checked ${#files[@]} files, $bad not formatted"
[ $bad -eq 0 ]
