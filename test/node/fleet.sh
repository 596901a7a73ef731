#!/usr/bin/env bash
# ctest rostest_fleet (arg: the drs binary): fleet.launch with 3 actors and one trainer on the
# tiny preset in the tiny room (200-step episodes). Checks that the trainer's /diagnostics shows
# the frames of each actor and its updates per second, that every actor loads the trainer's
# checkpoint (between episodes), and, after the launch ends, that the trainer's replay holds 3
# streams and that no sampled sequence crosses two: neither by stream id nor by the ground-truth
# poses (one step moves at most 0.5 in the tiny room; a sequence that joined two actors' steps
# would jump between their places).
set -uo pipefail
DRS="$1"
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
FAIL_TAIL=30
source "$HERE/../../scripts/ros_scratch.sh" /tmp/drs_fleet_test.XXXXXX 16000

echo "1. fleet.launch: 3 actors, one trainer"
# A checkpoint after every update: the actors (fast on the tiny preset) see one while they run.
roslaunch dr_strategy fleet.launch actors:=3 preset:=tiny world:="$HERE/../data/tiny_room.yaml" run:="$TMP/fleet" \
  frames:=4000 checkpoint_every:=1 > "$TMP/fleet.log" 2>&1 & lpid=$!; PIDS+=($lpid)

echo "2. /diagnostics: frames per actor and updates per second"
timeout 120 /usr/bin/python3 - > "$TMP/diagnostics.log" 2>&1 <<'PY' || fail "no trainer diagnostics with three actors and updates"
import rospy
from diagnostic_msgs.msg import DiagnosticArray
rospy.init_node("fleet_test_diagnostics", anonymous=True)
actors = ["/actor%d/dr_strategy" % i for i in range(3)]
while not rospy.is_shutdown():
    msg = rospy.wait_for_message("/diagnostics", DiagnosticArray, timeout=100)
    for s in msg.status:
        if not s.name.endswith("trainer"):
            continue
        v = {kv.key: kv.value for kv in s.values}
        if all(int(v.get("frames from " + a, "0")) > 0 for a in actors) and int(v["updates"]) > 0 \
                and float(v["updates per second"]) > 0 and v["replay streams"] == "3":
            print(", ".join("%s: %s" % kv for kv in sorted(v.items())))
            raise SystemExit(0)
PY
echo "   $(cat "$TMP/diagnostics.log")"

echo "3. every actor loads the trainer's checkpoint (at an episode start)"
for i in 0 1 2; do
  for k in $(seq 240); do
    grep -aq "/actor$i/dr_strategy: loaded the learner's checkpoint $TMP/fleet/trainer/checkpoint.pt ([1-9]" "$TMP/fleet.log" && break
    sleep 0.5
  done
  got=$(grep -a "/actor$i/dr_strategy: loaded the learner's checkpoint" "$TMP/fleet.log" | tail -1 | sed 's/.*checkpoint //; s/\x1b\[0m//')
  echo "   actor$i: $got"
  [ -n "$got" ] || fail "actor$i did not load the trainer's checkpoint"
done

echo "4. the actors finish their frames; Ctrl-C ends the fleet, the trainer checkpoints"
for k in $(seq 240); do
  [ "$(grep -ac "dr_strategy: training done after" "$TMP/fleet.log")" -ge 3 ] && break
  sleep 0.5
done
[ "$(grep -ac "dr_strategy: training done after" "$TMP/fleet.log")" -ge 3 ] || fail "the actors did not finish their frames"
kill -INT $lpid; wait $lpid 2>/dev/null
grep -aq "trainer: checkpoint .*$TMP/fleet/trainer/checkpoint.pt" "$TMP/fleet.log" || fail "the trainer wrote no checkpoint"
for i in 0 1 2; do
  grep -aq "experience from /actor$i/dr_strategy into replay stream" "$TMP/fleet.log" || fail "no stream for actor$i"
done

echo "5. the trainer's replay: 3 streams, no sampled sequence crosses two"
"$DRS" replay --data "$TMP/fleet/trainer/replay" --length 16 --samples 2000 > "$TMP/replay.log" 2>&1 || fail "drs replay"
sed 's/^/   /' "$TMP/replay.log"
grep -q "^streams=3 crossing=0 " "$TMP/replay.log" || fail "the replay does not hold 3 streams without crossings"
/usr/bin/python3 -c "import sys; m = float(sys.argv[1]); sys.exit(0 if 0 < m <= 0.51 else 1)" \
  "$(sed -n 's/.* max_move=\([0-9.e+-]*\)$/\1/p' "$TMP/replay.log")" || fail "a sampled sequence jumps further than one step"
echo "PASS"
