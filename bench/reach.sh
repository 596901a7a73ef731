#!/usr/bin/env bash
# Control rate of goal reaching and the policy's per-step latency, one torch thread, for the cpu
# and paper presets: in-process (makeEnv), through the simulator's ~step (RosEnv), and through the
# dr_strategy node's reach_goal_image service. Usage: bench/reach.sh [STEPS] (default 2000).
# It times the learned policies (the highway, then the achiever): the cpu preset's own way of
# reaching, a search in imagination at every step (agent.achiever.planner gradient over a route
# graph), runs at about 7 to 10 steps/s and is set aside here with POLICY.
# Needs a build (scripts/build); starts its own roscore on a spare port and stops it at the end.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
WS="${DRS_WS:-$ROOT/ws}"
STEPS="${1:-2000}"
export PATH="/usr/bin:$PATH"
set +u; source "$WS/devel/setup.bash"; set -u
BIN="$WS/devel/lib/dr_strategy"
TMP="$(mktemp -d /tmp/drs_bench_reach.XXXXXX)"
export ROS_MASTER_URI="http://127.0.0.1:$((14000 + $$ % 1000))" ROS_HOME="$TMP"
PIDS=()
stop() { for p in "${PIDS[@]}"; do kill -INT "$p" 2>/dev/null || true; wait "$p" 2>/dev/null || true; done; PIDS=(); }
trap 'stop; rm -rf "$TMP"' EXIT
roscore -p "${ROS_MASTER_URI##*:}" > "$TMP/roscore.log" 2>&1 & PIDS+=($!)
for i in $(seq 50); do rostopic list > /dev/null 2>&1 && break; sleep 0.2; done
POLICY=(--set agent.route.mode=highway --set agent.achiever.planner=policy)
for preset in cpu paper; do
  size=$([ "$preset" = cpu ] && echo 32 || echo 64)
  echo "== $preset preset ($size px), one thread"
  "$BIN/simulator" __name:=simulator _image_size:=$size > "$TMP/sim.log" 2>&1 & SIM=$!
  "$BIN/bench_reach" --preset $preset "${POLICY[@]}" --steps "$STEPS" --threads 1 --ros | grep -v "^$"
  "$BIN/bench_reach" --preset $preset "${POLICY[@]}" --make-run "$TMP/run_$preset" > /dev/null
  OMP_NUM_THREADS=1 "$BIN/dr_strategy" __name:=dr_strategy _mode:=serve _run:="$TMP/run_$preset" _threads:=1 \
    > "$TMP/agent.log" 2>&1 & AG=$!
  "$BIN/bench_reach" --service --steps "$STEPS"
  kill -INT $AG $SIM; wait $AG $SIM 2>/dev/null || true
done
