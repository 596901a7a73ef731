#!/usr/bin/env bash
# ctest rostest_launch_end: `roslaunch dr_strategy train.launch` with no roscore running (roslaunch
# starts its own master) must end by itself when training is done, with exit code 0 and without
# roslaunch's "REQUIRED process has died" banner (dr_strategy's ~end_launch).
set -uo pipefail
TMP="$(mktemp -d /tmp/drs_launch_end.XXXXXX)"
trap 'rm -rf "$TMP"' EXIT
PORT=$((14000 + $$ % 2000))
export ROS_MASTER_URI="http://127.0.0.1:$PORT" ROS_HOME="$TMP/ros_home"
timeout 100 roslaunch -p "$PORT" dr_strategy train.launch preset:=tiny frames:=300 seed:=2 threads:=1 run:="$TMP/run" \
  > "$TMP/train.log" 2>&1
rc=$?
fail() { echo "FAIL: $*"; tail -30 "$TMP/train.log"; exit 1; }
[ "$rc" -ne 124 ] || fail "train.launch did not end by itself within 100 s"
[ "$rc" -eq 0 ] || fail "train.launch exit code $rc"
[ -s "$TMP/run/checkpoint.pt" ] || fail "no checkpoint"
grep -q "REQUIRED process" "$TMP/train.log" && fail "the REQUIRED process banner"
echo "train.launch with its own master ended by itself (exit 0)"
