#!/usr/bin/env bash
# ctest rostest_launch_end: `roslaunch dr_strategy train.launch`, then eval.launch on its run, with
# no roscore running (roslaunch starts its own master) must each end by themselves when done, with
# exit code 0 and without roslaunch's "REQUIRED process has died" banner (~end_launch of
# dr_strategy and eval_goals).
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
timeout 100 roslaunch -p "$PORT" dr_strategy eval.launch preset:=tiny run:="$TMP/run" trials:=1 max_steps:=20 \
  starts:=near:2 threads:=1 out:="$TMP/eval" > "$TMP/eval.log" 2>&1
rc=$?
[ "$rc" -ne 124 ] || { tail -30 "$TMP/eval.log"; fail "eval.launch did not end by itself within 100 s"; }
[ "$rc" -eq 0 ] || { tail -30 "$TMP/eval.log"; fail "eval.launch exit code $rc"; }
[ -s "$TMP/eval/eval.json" ] || { tail -30 "$TMP/eval.log"; fail "no eval.json"; }
grep -q "REQUIRED process" "$TMP/eval.log" && fail "eval.launch ended with the REQUIRED process banner"
grep -q '"starts": "near:2"' "$TMP/eval/eval.json" || fail "eval.json does not record the near starts"
echo "train.launch and eval.launch with their own master ended by themselves (exit 0)"
