#!/usr/bin/env bash
# docker/compose picks the compose tool this machine has (issue 21: the README's `docker compose`
# said "unknown command" on Debian 12, which ships docker-compose 1.29 and no plugin). Each case
# puts stand-ins for the tools on an otherwise empty PATH: what is tested is the choice and that
# the arguments pass unchanged, not the tools.
#   compose_wrapper_test.sh SOURCE_DIR
set -euo pipefail
src=$(cd "$1" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "compose_wrapper: FAIL: $*" >&2; exit 1; }
# stand_in NAME EXIT_OF_COMPOSE_VERSION: a tool that prints its name and arguments.
stand_in() {
  printf '#!/bin/bash\n[[ "$1 $2" == "compose version" ]] && exit %s\necho "%s $*"\n' "$2" "$1" \
    > "$tmp/bin/$1"
  chmod +x "$tmp/bin/$1"
}
wrapper() { PATH="$tmp/bin" /bin/bash "$src/docker/compose" "$@"; }
case_of() {  # case_of TOOLS...: a PATH with these stand-ins only
  rm -rf "$tmp/bin"
  mkdir -p "$tmp/bin"
  for t in "$@"; do stand_in "${t%:*}" "${t#*:}"; done
}

case_of docker:0 docker-compose:0 podman-compose:0
[[ $(wrapper --which) == "docker compose" ]] || fail "the plugin first: $(wrapper --which)"
[[ $(wrapper -f a.yaml up --exit-code-from supervisor) == "docker compose -f a.yaml up --exit-code-from supervisor" ]] \
  || fail "arguments: $(wrapper -f a.yaml up --exit-code-from supervisor)"
case_of docker:1 docker-compose:0 podman-compose:0  # Debian 12: docker without the plugin
[[ $(wrapper --which) == docker-compose ]] || fail "without the plugin: $(wrapper --which)"
[[ $(wrapper -f a.yaml up) == "docker-compose -f a.yaml up" ]] || fail "arguments to docker-compose"
case_of podman-compose:0
[[ $(wrapper --which) == podman-compose ]] || fail "podman only: $(wrapper --which)"
case_of
rc=0
wrapper up > /dev/null 2> "$tmp/err" || rc=$?
[[ $rc -eq 127 ]] || fail "none installed: exit $rc"
grep -q "docker-compose or podman-compose" "$tmp/err" || fail "none installed: $(cat "$tmp/err")"
echo "compose_wrapper: plugin, then docker-compose, then podman-compose; arguments unchanged; none: exit 127"
