#!/usr/bin/env bash
# The four-process bench in containers, for real (issue 7): builds the image (docker/Dockerfile),
# brings docker/compose.yaml up on a Docker daemon this test starts itself, waits for the
# supervisor's exit, checks the run directory on the host (summary complete, record identical to
# the in-process run of the same scenario) and tears everything down, also on failure.
#   containers_test.sh BUILD_DIR SOURCE_DIR [DOMAIN]
# Needs root, docker.io, docker-compose and debootstrap (scripts/setup); exits 77 (skipped)
# without root. The daemon's images and build cache live in /var/cache/armloop-docker, so a
# second run reuses the base image and the build cache; its socket and run state in a scratch
# folder. Without a registry the base image comes from debootstrap (minbase bookworm from the
# mirror apt uses here), imported as debian:bookworm.
set -euo pipefail
build=$1
src=$2
domain=${3:-45}
[[ $(id -u) -eq 0 ]] || { echo "containers: needs root (dockerd): skipped"; exit 77; }
tmp=$(mktemp -d)
cache=/var/cache/armloop-docker
mkdir -p "$cache"
export DOCKER_HOST="unix://$tmp/docker.sock"
project="armloop$$"
dockerd_pid=""
log() { echo "containers: $*"; }
docker() { /usr/bin/docker "$@"; }  # Debian's client, the daemon's version (another may be on PATH)
fail() {
  echo "containers: FAIL: $*" >&2
  for f in "$tmp"/*.log; do
    [[ -s $f ]] || continue
    echo "--- last lines of $(basename "$f"):" >&2
    tail -n 20 "$f" >&2
  done
  exit 1
}
compose() {
  ARMLOOP_RUNS="$tmp/runs" ARMLOOP_UID="$(id -u)" ARMLOOP_DOMAIN="$domain" \
    docker-compose -p "$project" -f "$src/docker/compose.yaml" "$@"
}
cleanup() {
  set +e
  if [[ -n $dockerd_pid ]]; then
    compose down --volumes --remove-orphans > /dev/null 2>&1
    kill "$dockerd_pid" 2> /dev/null  # the daemon this test started, by PID
    for _ in $(seq 1 100); do kill -0 "$dockerd_pid" 2> /dev/null || break; sleep 0.1; done
    kill -KILL "$dockerd_pid" 2> /dev/null
    ip link delete "al$$" 2> /dev/null
  fi
  # dockerd leaves its exec root's netns/default bind-mounted: unmount what is under tmp.
  awk -v t="$tmp" 'index($2, t) == 1 { print $2 }' /proc/mounts | sort -r | while read -r m; do
    umount "$m" 2> /dev/null
  done
  rm -rf "$tmp"
}
trap cleanup EXIT

# The daemon: its own bridge (al<pid>), socket and exec state in the scratch folder.
ip link add "al$$" type bridge
ip addr add 172.31.$((domain % 200)).1/24 dev "al$$"
ip link set "al$$" up
dockerd --data-root "$cache/root" --exec-root "$tmp/exec" --pidfile "$tmp/docker.pid" \
  -H "$DOCKER_HOST" --bridge "al$$" > "$tmp/dockerd.log" 2>&1 &
dockerd_pid=$!
for _ in $(seq 1 100); do docker info > /dev/null 2>&1 && break; sleep 0.2; done
docker info > /dev/null 2>&1 || fail "dockerd did not come up"
log "dockerd up (pid $dockerd_pid)"

# The base image: Debian bookworm from debootstrap when the daemon has none.
if ! docker image inspect debian:bookworm > /dev/null 2>&1; then
  mirror=$(apt-get indextargets --format '$(REPO_URI)' 'Identifier: Packages' 2> /dev/null \
    | grep -v security | head -n 1)
  [[ -n $mirror ]] || fail "no Debian mirror in apt's sources"
  SECONDS=0
  debootstrap --variant=minbase bookworm "$tmp/rootfs" "$mirror" > "$tmp/debootstrap.log" 2>&1 \
    || fail "debootstrap"
  tar -C "$tmp/rootfs" -c . | docker import - debian:bookworm > /dev/null
  rm -rf "$tmp/rootfs"
  log "base image debian:bookworm from debootstrap in ${SECONDS} s"
fi

SECONDS=0
docker build --network host -f "$src/docker/Dockerfile" -t armloop:latest "$src" \
  > "$tmp/build.log" 2>&1 || fail "docker build"
log "image built in ${SECONDS} s, $(docker image inspect armloop:latest --format '{{.Size}}' \
  | awk '{ printf "%.0f MB", $1 / 1e6 }')"

mkdir -p "$tmp/runs"
SECONDS=0
rc=0
compose up --no-build --exit-code-from supervisor > "$tmp/compose.log" 2>&1 || rc=$?
[[ $rc -eq 0 ]] || fail "the stack's supervisor exited $rc"
log "stack ran in ${SECONDS} s"
run="$tmp/runs/payload"
[[ -f $run/summary.json ]] || fail "no summary.json on the host"
grep -q '"complete": true' "$run/summary.json" || fail "the record is incomplete"
"$build/supervisor/armloop" run --mode inprocess --no-sensitivity-probe \
  "$src/supervisor/scenarios/payload.textproto" --out "$tmp/inprocess" --no-figures > /dev/null
cmp -s "$run/record.csv" "$tmp/inprocess/record.csv" \
  || fail "the containers' record differs from the in-process one"
log "record.csv identical to the in-process run ($(wc -l < "$run/record.csv") lines)"
