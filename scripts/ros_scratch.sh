# Sourced by the rostest scripts and the fleet benchmark: a scratch directory TMP (mktemp
# template $1), a private roscore on a port from $2 + pid % 2000 with ROS_HOME inside TMP, a
# PIDS array whose processes get SIGINT and are waited for on exit (then TMP is removed), and
# fail MSG, which prints the tail of every TMP/*.log and exits 1.
TMP="$(mktemp -d "$1")"
PORT=$(($2 + $$ % 2000))
export ROS_MASTER_URI="http://127.0.0.1:$PORT" ROS_HOME="$TMP/ros_home"
PIDS=()
cleanup() {
  for p in "${PIDS[@]}"; do kill -INT "$p" 2>/dev/null; done
  for p in "${PIDS[@]}"; do wait "$p" 2>/dev/null; done
  rm -rf "$TMP"
}
trap cleanup EXIT
fail() { echo "FAIL: $*"; for f in "$TMP"/*.log; do echo "--- $f"; tail -"${FAIL_TAIL:-20}" "$f"; done; exit 1; }
roscore -p "$PORT" > "$TMP/roscore.log" 2>&1 & PIDS+=($!)
for i in $(seq 50); do rostopic list > /dev/null 2>&1 && break; sleep 0.2; done
