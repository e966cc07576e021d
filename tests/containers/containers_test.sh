#!/usr/bin/env bash
# The four-process bench in containers, for real (issue 7): builds the image (docker/Dockerfile),
# brings docker/compose.yaml up on an engine this test starts itself, waits for the supervisor's
# exit, checks the run directory on the host (summary complete, record identical to the in-process
# run of the same scenario) and tears everything down (containers, networks, daemon), also on
# failure.
#   containers_test.sh ENGINE BUILD_DIR SOURCE_DIR DOMAIN [VARIANT]
#     ENGINE   docker: Debian's dockerd (started here, its socket in a scratch folder) and
#                      docker-compose
#              podman: podman with podman-compose (no daemon; runc, cgroupfs, a containers.conf of
#                      its own through CONTAINERS_CONF)
#     VARIANT  one-network (default): one network for the four containers
#              segments: docker/compose.segments.yaml on top: each controller on its own segment
#                      with the plant and the supervisor, so the controllers cannot reach each
#                      other at all
#              arm6: a 6-joint arm (scenario arm6-payload-fixed_pid), six controllers from
#                      docker/compose-joints 6 --segments, each on its own segment
#              host-network: docker/compose.host-network.yaml on top: the containers on the host's
#                      network, as for a bench spread over machines
#              discovery: the compose profile "discovery": discovery through a Fast DDS discovery
#                      server container instead of multicast; then the stack without the server,
#                      which must not meet (so the first run did not discover by multicast)
# Needs root, and the packages scripts/setup installs; exits 77 (skipped) without root. Images and
# build caches live in /var/cache/armloop-containers/<engine>, so a second run reuses the base
# image and the build cache. Without a registry the base image comes from debootstrap (minbase
# bookworm from the mirror apt uses here; its tarball is kept there too, shared by both engines)
# and is imported as debian:bookworm.
set -euo pipefail
engine=$1
build=$2
src=$3
domain=$4
variant=${5:-one-network}
[[ $(id -u) -eq 0 ]] || { echo "containers: needs root: skipped"; exit 77; }
case $engine in docker | podman) ;; *) echo "containers: engine docker or podman" >&2; exit 2 ;; esac
case $variant in one-network | segments | arm6 | host-network | discovery) ;; *)
  echo "containers: variant one-network, segments, arm6, host-network or discovery" >&2; exit 2 ;;
esac
tmp=$(mktemp -d)
cache=/var/cache/armloop-containers
mkdir -p "$cache/$engine"
project="armloop$$"
daemon_pid=""
engine_up=0
log() { echo "containers ($engine, $variant): $*"; }
fail() {
  echo "containers ($engine, $variant): FAIL: $*" >&2
  for f in "$tmp"/*.log; do
    [[ -s $f ]] || continue
    echo "--- last lines of $(basename "$f"):" >&2
    tail -n 25 "$f" >&2
  done
  exit 1
}

scenario=payload
joints=2
compose_files=(-f "$src/docker/compose.yaml")
[[ $variant == segments || $variant == arm6 ]] && compose_files+=(-f "$src/docker/compose.segments.yaml")
if [[ $variant == arm6 ]]; then
  scenario=arm6-payload-fixed_pid
  joints=6
  "$src/docker/compose-joints" 6 --segments --out "$tmp/compose.6-joints.yaml"
  compose_files+=(-f "$tmp/compose.6-joints.yaml")
fi
[[ $variant == host-network ]] && compose_files+=(-f "$src/docker/compose.host-network.yaml")
compose_env=(ARMLOOP_RUNS="$tmp/runs" ARMLOOP_UID="$(id -u)" ARMLOOP_DOMAIN="$domain"
  ARMLOOP_SCENARIO="$scenario")
[[ $variant == discovery ]] && compose_env+=(COMPOSE_PROFILES=discovery \
  ROS_DISCOVERY_SERVER=discovery-server:11811)

if [[ $engine == docker ]]; then
  export DOCKER_HOST="unix://$tmp/docker.sock"
  # Debian's client, the daemon's version (another one may come first on PATH).
  ctr() { /usr/bin/docker "$@"; }
  compose() { env "${compose_env[@]}" docker-compose -p "$project" "${compose_files[@]}" "$@"; }
else
  # podman without systemd or journald: cgroupfs, events to a file, runc (crun is not in this
  # sandbox's favour), ulimits this sandbox allows, its network configs in the scratch folder.
  cat > "$tmp/containers.conf" << EOF
[containers]
default_ulimits = ["nofile=20000:20000", "nproc=32768:32768"]
[engine]
runtime = "runc"
cgroup_manager = "cgroupfs"
events_logger = "file"
events_logfile_path = "$tmp/events.log"
tmp_dir = "$tmp/podman-tmp"
[network]
network_config_dir = "$tmp/cni"
EOF
  cat > "$tmp/storage.conf" << EOF
[storage]
driver = "overlay"
graphroot = "$cache/podman/storage"
runroot = "$tmp/podman-run"
EOF
  export CONTAINERS_CONF="$tmp/containers.conf" CONTAINERS_STORAGE_CONF="$tmp/storage.conf"
  mkdir -p "$tmp/cni" "$tmp/podman-tmp"
  ctr() { podman "$@"; }
  compose() { env "${compose_env[@]}" podman-compose -p "$project" "${compose_files[@]}" "$@"; }
fi

# The engines change the host's firewall and forwarding (dockerd: FORWARD policy DROP, its chains,
# bridge netfilter on; podman's CNI plugins: NAT rules), which would cut the network namespaces
# of tests/hosts, whose bridge then passes through iptables. All of it is put back as it was.
iptables-save > "$tmp/iptables.v4"
ip6tables-save > "$tmp/iptables.v6" 2> /dev/null || true
sysctls=(net.ipv4.ip_forward net.bridge.bridge-nf-call-iptables net.bridge.bridge-nf-call-ip6tables)
declare -A sysctl_before
for k in "${sysctls[@]}"; do sysctl_before[$k]=$(sysctl -n "$k" 2> /dev/null || echo 0); done
restore_host() {
  iptables-restore < "$tmp/iptables.v4"
  [[ -s $tmp/iptables.v6 ]] && ip6tables-restore < "$tmp/iptables.v6"
  for k in "${sysctls[@]}"; do
    [[ $(sysctl -n "$k" 2> /dev/null || echo "${sysctl_before[$k]}") == "${sysctl_before[$k]}" ]] \
      || sysctl -qw "$k=${sysctl_before[$k]}"
  done
}

cleanup() {
  set +e
  if [[ $engine_up -eq 1 ]]; then
    compose down > "$tmp/down.log" 2>&1
    if [[ $engine == podman ]]; then
      # podman-compose leaves the project's networks behind; podman removes its bridges with them.
      ctr network ls --format '{{.Name}}' | grep "^${project}_" | xargs -r podman network rm -f \
        > /dev/null 2>&1
    fi
  fi
  if [[ -n $daemon_pid ]]; then
    kill "$daemon_pid" 2> /dev/null  # the daemon this test started, by PID
    for _ in $(seq 1 100); do kill -0 "$daemon_pid" 2> /dev/null || break; sleep 0.1; done
    kill -KILL "$daemon_pid" 2> /dev/null
    ip link delete "al$$" 2> /dev/null
  fi
  restore_host
  # The engines leave bind mounts (netns, overlay) under the scratch folder: unmount them.
  awk -v t="$tmp" 'index($2, t) == 1 { print $2 }' /proc/mounts | sort -r | while read -r m; do
    umount "$m" 2> /dev/null
  done
  rm -rf "$tmp"
}
trap cleanup EXIT

if [[ $engine == docker ]]; then
  # The daemon: its own bridge (al<pid>) for the default network; socket and exec state in the
  # scratch folder.
  ip link add "al$$" type bridge
  ip addr add "172.31.$((domain % 200)).1/24" dev "al$$"
  ip link set "al$$" up
  dockerd --data-root "$cache/docker/root" --exec-root "$tmp/exec" --pidfile "$tmp/docker.pid" \
    -H "$DOCKER_HOST" --bridge "al$$" > "$tmp/dockerd.log" 2>&1 &
  daemon_pid=$!
  for _ in $(seq 1 100); do ctr info > /dev/null 2>&1 && break; sleep 0.2; done
  ctr info > /dev/null 2>&1 || fail "dockerd did not come up"
  log "dockerd up (pid $daemon_pid)"
fi
engine_up=1

# The base image: Debian bookworm from debootstrap when the engine has none. The tarball is kept
# for the other engine and the next run.
if ! ctr image inspect debian:bookworm > /dev/null 2>&1; then
  base="$cache/bookworm-minbase.tar"
  if [[ ! -s $base ]]; then
    mirror=$(apt-get indextargets --format '$(REPO_URI)' 'Identifier: Packages' 2> /dev/null \
      | grep -v security | head -n 1)
    [[ -n $mirror ]] || fail "no Debian mirror in apt's sources"
    SECONDS=0
    debootstrap --variant=minbase bookworm "$tmp/rootfs" "$mirror" > "$tmp/debootstrap.log" \
      2>&1 || fail "debootstrap"
    tar -C "$tmp/rootfs" -c . > "$base.part" && mv "$base.part" "$base"
    rm -rf "$tmp/rootfs"
    log "debootstrap of the base in ${SECONDS} s"
  fi
  ctr import "$base" debian:bookworm > "$tmp/import.log" 2>&1 || fail "import of the base image"
  log "base image debian:bookworm imported"
fi

SECONDS=0
ctr build --network host -f "$src/docker/Dockerfile" -t armloop:latest "$src" \
  > "$tmp/build.log" 2>&1 || fail "$engine build"
log "image built in ${SECONDS} s, $(ctr image inspect armloop:latest --format '{{.Size}}' \
  | awk '{ printf "%.0f MB", $1 / 1e6 }')"

mkdir -p "$tmp/runs"
SECONDS=0
rc=0
compose up --no-build --exit-code-from supervisor > "$tmp/compose.log" 2>&1 || rc=$?
[[ $rc -eq 0 ]] || fail "the stack's supervisor exited $rc"
log "stack up to the supervisor's exit in ${SECONDS} s"
run="$tmp/runs/$scenario"
[[ -f $run/summary.json ]] || fail "no summary.json on the host"
timing=$(
  python3 - "$run/summary.json" << 'EOF'
import json, sys
d = json.load(open(sys.argv[1]))
assert d["complete"] is True, "incomplete"
assert d["steps_recorded"] == d["steps_expected"], (d["steps_recorded"], d["steps_expected"])
t = d["timing"]
print("first step %.2f s after the supervisor started, %.0f steps/s"
      % (t.get("first_step_s", float("nan")), t["steps_per_second"]))
EOF
) || fail "summary.json: not a complete run"
log "summary complete: $timing"
"$build/supervisor/armloop" run --mode inprocess \
  "$src/supervisor/scenarios/$scenario.textproto" --out "$tmp/inprocess" --no-figures > /dev/null
cmp -s "$run/record.csv" "$tmp/inprocess/record.csv" \
  || fail "the containers' record differs from the in-process one"
log "record.csv identical to the in-process run ($(wc -l < "$run/record.csv") lines)"

case $variant in
  segments | arm6)
    # Each controller's container has one interface, on its own segment.
    for ((c = 1; c <= joints; ++c)); do
      nets=$(ctr inspect "$(compose ps -q controller-$c)" \
        --format '{{range $k, $v := .NetworkSettings.Networks}}{{$k}} {{end}}')
      [[ $nets == "${project}_joint-$c " ]] || fail "controller-$c on networks '$nets'"
    done
    log "controller-1 .. controller-$joints each on its own segment only"
    ;;
  host-network)
    for c in plant controller-1; do
      mode=$(ctr inspect "$(compose ps -q $c)" --format '{{.HostConfig.NetworkMode}}')
      [[ $mode == host ]] || fail "$c: network mode '$mode'"
    done
    log "the containers ran on the host's network"
    ;;
  discovery)
    # The same stack pointed at a name that resolves but runs no server (the plant): nobody may
    # find anybody, which shows the run above found its peers through the server, not multicast.
    compose down > /dev/null 2>&1
    compose_env=(ARMLOOP_RUNS="$tmp/runs-no-server" ARMLOOP_UID="$(id -u)" ARMLOOP_DOMAIN="$domain"
      ARMLOOP_SCENARIO="$scenario" ROS_DISCOVERY_SERVER=plant:11811)
    mkdir -p "$tmp/runs-no-server"
    rc=0
    compose up --no-build --exit-code-from supervisor > "$tmp/compose-no-server.log" 2>&1 || rc=$?
    [[ $rc -ne 0 ]] || fail "a stack without its discovery server still ran"
    # Whichever gives up first: the supervisor (ready timeout) or a peer (no scenario).
    grep -qE "not ready within .* s: plant \(never seen\)|no scenario on armloop/scenario" \
      "$tmp/compose-no-server.log" \
      || fail "without the server: not the expected failure (compose-no-server.log)"
    [[ ! -f $tmp/runs-no-server/$scenario/record.csv ]] || fail "without the server: a record"
    log "without the server (ROS_DISCOVERY_SERVER=plant:11811) nobody met: discovery was the server's"
    ;;
esac
