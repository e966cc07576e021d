# shellcheck shell=bash disable=SC2034
# Hosts as Linux network namespaces, for tests/hosts/hosts_test.sh and scripts/bench-hosts.
# Source it; do not run it. Needs root (ip netns, veth, bridge, tc).
#
#   hosts_up DOMAIN JOINTS   one namespace per host: plant, c1..cN (controller hosts), sup
#                            (supervisor), each with one veth on a bridge that lives in a namespace
#                            of its own (nothing is added to the root namespace); addresses
#                            10.77.DOMAIN.0/24 that this file assigns: plant .1, supervisor .2,
#                            controller i .(10+i), extra hosts xI (hosts_extra="x1 ...") .(100+I);
#                            a multicast route on each host's veth; lo up.
#   host_run HOST SECONDS LOG CMD...  runs CMD in HOST's namespace (host name HOST) under
#                            `timeout`, in the background, output to LOG; its PID is in
#                            host_last_pid and appended to hosts_pids.
#   host_link HOST up|down   the host's end of its link
#   host_tx_bytes HOST       bytes the host sent on its link so far
#   hosts_down               kills what runs in the namespaces (they are ours), deletes them.
# Names are unique per process (al<pid>...), so parallel runs do not clash.

hosts_prefix="al$$"
hosts_pids=()
hosts_ns=()
hosts_domain=""
hosts_joints=0

hosts_ns_of() { echo "${hosts_prefix}-$1"; }  # HOST -> namespace name
hosts_if_of() { echo "${hosts_prefix}$1"; }    # HOST -> its veth (<= 15 chars: al + pid + host)
hosts_extra=""                                 # more hosts (x1, x2, ...: e.g. an intruder)
hosts_addr_of() {                              # HOST -> its IPv4 address
  case $1 in
    plant) echo "10.77.$hosts_domain.1" ;;
    sup) echo "10.77.$hosts_domain.2" ;;
    x*) echo "10.77.$hosts_domain.$((100 + ${1#x}))" ;;
    c*) echo "10.77.$hosts_domain.$((10 + ${1#c}))" ;;
    *) return 1 ;;
  esac
}
hosts_list() {
  local h=(plant sup)
  for j in $(seq 1 "$hosts_joints"); do h+=("c$j"); done
  echo "${h[@]}" $hosts_extra
}

hosts_up() {
  hosts_domain=$1
  hosts_joints=$2
  local br
  br=$(hosts_ns_of br)
  ip netns add "$br"
  hosts_ns+=("$br")
  ip -n "$br" link set lo up
  ip -n "$br" link add br0 type bridge mcast_snooping 0
  ip -n "$br" link set br0 up
  for h in $(hosts_list); do
    local ns dev
    ns=$(hosts_ns_of "$h")
    dev=$(hosts_if_of "$h")
    ip netns add "$ns"
    hosts_ns+=("$ns")
    ip link add "$dev" type veth peer name "${dev}b"
    ip link set "$dev" netns "$ns"
    ip link set "${dev}b" netns "$br"
    ip -n "$br" link set "${dev}b" master br0
    ip -n "$br" link set "${dev}b" up
    ip -n "$ns" link set lo up
    ip -n "$ns" addr add "$(hosts_addr_of "$h")/24" dev "$dev"
    ip -n "$ns" link set "$dev" up
    # SPDP goes to 239.255.0.1: without a route for it, sendto fails (no default route here).
    ip -n "$ns" route add 224.0.0.0/4 dev "$dev"
  done
}

host_run() {
  local h=$1 secs=$2 log=$3
  shift 3
  # Its own UTS namespace too, so that the process reports the host name HOST (summary.json's
  # processes[].host). `timeout` forwards TERM to the command and kills it 5 s later.
  ip netns exec "$(hosts_ns_of "$h")" unshare --uts -- sh -c 'hostname "$0"; exec "$@"' "$h" \
    timeout -k 5 "$secs" "$@" > "$log" 2>&1 &
  hosts_pids+=($!)
  host_last_pid=$!
}

# host_link HOST up|down: the host's own end of its link (what a pulled cable does to it).
host_link() { ip -n "$(hosts_ns_of "$1")" link set "$(hosts_if_of "$1")" "$2"; }

host_tx_bytes() {
  ip -n "$(hosts_ns_of "$1")" -s -j link show "$(hosts_if_of "$1")" |
    /usr/bin/python3 -c 'import json,sys; print(json.load(sys.stdin)[0]["stats64"]["tx"]["bytes"])'
}

hosts_down() {
  local pid ns
  # Every process in our namespaces is one we started (directly or as a child of one).
  for pid in "${hosts_pids[@]}"; do kill -TERM "$pid" 2> /dev/null || true; done
  for _ in $(seq 1 30); do
    local alive=0
    for ns in "${hosts_ns[@]}"; do
      [[ -n $(ip netns pids "$ns" 2> /dev/null) ]] && alive=1
    done
    [[ $alive -eq 0 ]] && break
    sleep 0.1
  done
  for ns in "${hosts_ns[@]}"; do
    for pid in $(ip netns pids "$ns" 2> /dev/null); do kill -KILL "$pid" 2> /dev/null || true; done
  done
  for pid in "${hosts_pids[@]}"; do kill -KILL "$pid" 2> /dev/null || true; done
  for ns in "${hosts_ns[@]}"; do ip netns del "$ns" 2> /dev/null || true; done
  hosts_ns=()
  hosts_pids=()
}

# hosts_check_root: a message and exit code 77 (ctest: skipped) when namespaces cannot be made.
hosts_check_root() {
  if [[ $(id -u) -ne 0 ]]; then
    echo "hosts: needs root (ip netns); skipped" >&2
    exit 77
  fi
  local probe="${hosts_prefix}-probe"
  if ! ip netns add "$probe" 2> /dev/null; then
    echo "hosts: ip netns add fails here; skipped" >&2
    exit 77
  fi
  ip netns del "$probe"
}
