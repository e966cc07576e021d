# Shared by the process suites (distributed_test.sh, faults_test.sh): sourced after the caller
# set `suite` (the name in messages), `build`, `src` and `case_name`.
#
# Every process a case starts goes into `started`; on exit they are killed by PID (only those)
# and the scratch directory is removed. KEEP=1 in the environment keeps the directory (its path
# is printed) for a look at the run directories and logs after a failure.
#
# On failure, fail() prints the last lines of every *.out log in the scratch directory: the
# output of each process run the case made, which is what CI shows of a failed test.
armloop="$build/supervisor/armloop"
supervisor="$build/supervisor/armloop-supervisor"
plant="$build/plant_service/armloop-plant"
controller="$build/controller_service/armloop-controller"
scen="$src/supervisor/scenarios"
py=/usr/bin/python3
tmp=$(mktemp -d)
started=()
cleanup() {
  for pid in "${started[@]}"; do kill -KILL "$pid" 2> /dev/null || true; done
  if [[ -n ${KEEP:-} ]]; then
    echo "$suite[$case_name]: KEEP: scratch directory kept: $tmp" >&2
  else
    rm -rf "$tmp"
  fi
}
trap cleanup EXIT
fail() {
  echo "$suite[$case_name]: FAIL: $*" >&2
  local f
  for f in "$tmp"/*.out; do
    [[ -s $f ]] || continue
    echo "--- last lines of $(basename "$f"):" >&2
    tail -n 15 "$f" >&2
  done
  exit 1
}
log() { echo "$suite[$case_name]: $*"; }
# wait_for_file_line FILE PATTERN SECONDS: until FILE has a line matching PATTERN (bounded poll).
wait_for_file_line() {
  local _
  for _ in $(seq 1 $(($3 * 10))); do
    grep -q -- "$2" "$1" 2> /dev/null && return 0
    sleep 0.1
  done
  return 1
}

# brief_losses_only SUMMARY_JSON RC: the exit code a run with processes is judged by where what it
# tests is not the loop's timing. 4 processes on 2 cores: now and then a controller misses 3
# periods (free-run; a restart's process start beside it makes that likelier; in ci-like bursts of
# them, 2 % of the periods missed) and the plant holds the joint. The verdict says degraded and
# names each loss, and the missed deadlines beyond the allowed share (exit 1); when those are all
# it says, this logs their count and prints 0. Any other problem, or another exit code, is
# printed unchanged for the caller to fail on.
brief_losses_only() {
  local json=$1 rc=$2 n
  if [[ $rc -ne 1 || ! -f $json ]]; then
    echo "$rc"
    return
  fi
  n=$(summary "$json" "len(d['verdict']['problems']) if all(' without a scripted fault, ' in p or ' missed deadlines in ' in p for p in d['verdict']['problems']) else -1")
  if [[ $n -gt 0 ]]; then
    log "verdict degraded by $n brief unscripted losses (the machine's scheduling): counted" >&2
    echo 0
  else
    echo "$rc"
  fi
}

# same_record A B: record.csv and events.csv byte for byte, and every weight checkpoint.
same_record() {
  cmp -s "$1/record.csv" "$2/record.csv" || fail "record.csv differs: $1 vs $2"
  cmp -s "$1/events.csv" "$2/events.csv" || fail "events.csv differs: $1 vs $2"
  for w in "$1"/weights-*.textproto; do
    [[ -e $w ]] || continue
    cmp -s "$w" "$2/$(basename "$w")" || fail "$(basename "$w") differs"
  done
}

# writer_commands SUMMARY_JSON JOINT GUID: how many commands for JOINT the verdict says the writer
# GUID sent (JointOwners' "joint J: N commands from writer GUID, ..."), 0 if it does not name it.
writer_commands() {
  "$py" - "$1" "$2" "$3" << 'PY'
import json, sys
d = json.load(open(sys.argv[1]))
joint, guid = sys.argv[2], sys.argv[3]
print(sum(int(p.split(" ")[2]) for p in d["verdict"]["problems"]
          if p.startswith("joint %s: " % joint) and (" from writer %s," % guid) in p))
PY
}

# summary FILE EXPR: a value of summary.json (d is the parsed file); fails, naming the file, if
# it is missing.
summary() {
  [[ -f $1 ]] || fail "no $1"
  "$py" -c "import json,sys; d=json.load(open(sys.argv[1])); print($2)" "$1"
}
