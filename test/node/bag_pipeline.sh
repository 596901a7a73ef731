#!/usr/bin/env bash
# ctest rostest_bag_pipeline (arg: the bench_reach binary, unused but keeps the build order):
# record a bag in a short training session (train.launch record:=true, tiny preset), train the
# trainer on it, and check that a serving dr_strategy node reloads the trainer's checkpoint; a
# truncated copy of the bag is read up to the damage with a warning; a trainer killed with -9
# resumes its replay (not reading the bag again) and counts updates on from its checkpoint; a
# bag that starts mid-episode starts an episode in replay; offline_train.launch learns from the
# live topic alone.
set -uo pipefail
source "$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/../../scripts/ros_scratch.sh" /tmp/drs_bag_test.XXXXXX 12000

echo "1. training session with record:=true"
timeout 120 roslaunch dr_strategy train.launch preset:=tiny frames:=300 seed:=1 record:=true run:="$TMP/run" \
  > "$TMP/train.log" 2>&1 || fail "train.launch"
[ -s "$TMP/run/checkpoint.pt" ] || fail "no checkpoint after training"
[ -f "$TMP/run/experience.bag" ] || fail "no bag recorded"
grep -q "REQUIRED process" "$TMP/train.log" && fail "train.launch ended with the REQUIRED process banner"
grep -q "asked /simulator to shut down" "$TMP/train.log" || fail "dr_strategy did not shut the simulator down"
n=$(rosbag info -y -k messages "$TMP/run/experience.bag")
echo "   recorded $n experience messages"
[ "$n" -ge 250 ] || fail "bag holds only $n messages"

echo "2. serve the run; the trainer learns from the bag and announces a checkpoint"
roslaunch dr_strategy serve.launch preset:=tiny run:="$TMP/run" > "$TMP/serve.log" 2>&1 & spid=$!; PIDS+=($spid)
before=$(timeout 60 rostopic echo -n 1 -p /dr_strategy/loaded_checkpoint 2>/dev/null | tail -1)
echo "   serving: $before"
[ -n "$before" ] || fail "dr_strategy did not publish loaded_checkpoint"
timeout 120 rosrun dr_strategy trainer _bags:="$TMP/run/experience.bag" _out:="$TMP/run" _live:=false \
  _updates:=5 _checkpoint_every:=5 > "$TMP/trainer.log" 2>&1 || fail "trainer"
grep -q "read $n of $n experience messages" "$TMP/trainer.log" || fail "trainer did not read the whole bag"
after=""
for i in $(seq 60); do
  after=$(timeout 5 rostopic echo -n 1 -p /dr_strategy/loaded_checkpoint 2>/dev/null | tail -1)
  [ -n "$after" ] && [ "$after" != "$before" ] && break
  sleep 0.5
done
echo "   reloaded: $after"
[ "$after" != "$before" ] || fail "dr_strategy did not reload the trainer's checkpoint"

echo "3. a truncated bag is read up to the damage"
size=$(stat -c %s "$TMP/run/experience.bag")
head -c $((size * 2 / 3)) "$TMP/run/experience.bag" > "$TMP/truncated.bag"
timeout 120 rosrun dr_strategy trainer _bags:="$TMP/truncated.bag" _out:="$TMP/offline" _preset:=tiny _live:=false \
  _updates:=3 > "$TMP/truncated.log" 2>&1 || fail "trainer on a truncated bag"
grep -q "bytes skipped after damage" "$TMP/truncated.log" || fail "no damage warning"
got=$(grep -o "read [0-9]* experience messages" "$TMP/truncated.log" | grep -o "[0-9]*" | head -1)
echo "   read $got of $n messages from the truncated bag"
[ "${got:-0}" -ge $((n / 2)) ] || fail "read only ${got:-0} messages of the truncated bag"
[ -s "$TMP/offline/checkpoint.pt" ] || fail "no checkpoint from the truncated bag"
kill -INT $spid; wait $spid 2>/dev/null

echo "4. kill -9 of the trainer: the restart resumes its replay and counts updates on"
# rosrun execs the trainer, so $! is the trainer itself (a timeout wrapper would take the signal).
rosrun dr_strategy trainer _bags:="$TMP/run/experience.bag" _out:="$TMP/killed" _preset:=tiny _live:=false \
  _updates:=100000 _checkpoint_every:=3 > "$TMP/killed1.log" 2>&1 & tpid=$!; PIDS+=($tpid)
for i in $(seq 120); do grep -q "updates, $n replay frames" "$TMP/killed1.log" && \
  [ "$(grep -c "trainer: checkpoint" "$TMP/killed1.log")" -ge 3 ] && break; sleep 0.5; done
kill -9 $tpid; wait $tpid 2>/dev/null
ck=$(sed -n 's/^updates: \([0-9]*\)$/\1/p' "$TMP/killed/state.yaml")
[ -n "$ck" ] && [ "$ck" -ge 3 ] || fail "the trainer wrote no checkpoint after updates before the kill"
rosrun dr_strategy trainer _bags:="$TMP/run/experience.bag" _out:="$TMP/killed" _preset:=tiny _live:=false \
  _updates:=100000 _checkpoint_every:=3 > "$TMP/killed2.log" 2>&1 & tpid=$!; PIDS+=($tpid)
for i in $(seq 120); do grep -q "upd $((ck + 1)) " "$TMP/killed2.log" && break; sleep 0.5; done
kill -INT $tpid; wait $tpid
grep -q "already in the run's replay" "$TMP/killed2.log" || fail "the restarted trainer read the bag again"
grep -q "resuming $TMP/killed at frame $n (.*$n replay steps" "$TMP/killed2.log" || fail "the restart did not resume $n replay steps"
grep -q "upd $((ck + 1)) " "$TMP/killed2.log" || fail "the restart's progress does not count on from update $ck"
grep -q "stopped (SIGINT\|stopped (shutdown" "$TMP/killed2.log" || fail "SIGINT did not stop the trainer with a checkpoint"
echo "   resumed at update $ck with $n replay steps"

echo "5. a bag that starts mid-episode starts an episode in replay"
rosbag filter "$TMP/run/experience.bag" "$TMP/late.bag" "m.frame > 100" > /dev/null 2>&1 || fail "rosbag filter"
timeout 120 rosrun dr_strategy trainer _bags:="$TMP/late.bag" _out:="$TMP/late" _preset:=tiny _live:=false \
  _updates:=1 > "$TMP/late.log" 2>&1 || fail "trainer on the late bag"
/usr/bin/python3 - "$TMP/late/replay/chunk_000000000.drsr" <<'PY' || fail "the first step of the late bag is not an episode start"
import struct, sys
d = open(sys.argv[1], "rb").read()
size, adim, count = struct.unpack("<I", d[12:16])[0], struct.unpack("<I", d[16:20])[0], struct.unpack("<Q", d[32:40])[0]
flags = d[40 + count * (size * size * 3 + adim * 4):]
sys.exit(0 if flags[0] & 1 else 1)
PY

echo "6. offline_train.launch live:=true without bags learns from the live topic"
roslaunch dr_strategy offline_train.launch live:=true out:="$TMP/live" preset:=tiny \
  > "$TMP/live.log" 2>&1 & lpid=$!; PIDS+=($lpid)
timeout 120 roslaunch dr_strategy train.launch preset:=tiny frames:=250 seed:=2 wait_for_subscribers:=1 run:="$TMP/live_src" \
  > "$TMP/live_src.log" 2>&1 || fail "train.launch feeding the live trainer"
sleep 2
kill -INT $lpid; wait $lpid 2>/dev/null
grep -q "requires the 'bags' arg" "$TMP/live.log" && fail "offline_train.launch live:=true needs bags"
grep -q "trainer: drstrategy agent, preset tiny" "$TMP/live.log" || fail "the live trainer received no experience"
grep -q "trainer: checkpoint .*$TMP/live/checkpoint.pt" "$TMP/live.log" || fail "the live trainer wrote no checkpoint"
echo "PASS"
