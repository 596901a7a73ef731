#!/usr/bin/env bash
# ctest fault_injection (arg: the drs binary): kills `drs train` on the tiny preset at random
# moments, with kill -9 (several times) and with SIGINT and SIGTERM, reruns the same command
# each time and checks that the run directory stays consistent: the checkpoint's state.yaml and
# the replay chunks on disk agree after every kill and resume, a kill -9 loses at most one
# checkpoint interval, and SIGINT / SIGTERM lose nothing (exit 130 / 143 after a checkpoint).
set -uo pipefail
DRS="$1"
TMP="$(mktemp -d /tmp/drs_fault.XXXXXX)"
trap 'rm -rf "$TMP"' EXIT
RUN="$TMP/run"
EVERY=100   # checkpoint interval (frames) for this test
FRAMES=600     # target of the kill -9 sessions
ENDLESS=1000000  # target of the SIGINT / SIGTERM sessions: they must still be running when signalled
# The frame target is not part of a run's identity, so each session may set its own.
cmd() { CMD=("$DRS" train --world four_rooms --preset tiny --frames "$1" --seed 1 --out "$RUN" --threads 1 --no-eval
     --set agent.train.seed_frames=300 --set agent.train.checkpoint_every=$EVERY --set replay.chunk=20); }
cmd "$FRAMES"
RANDOM=$$
fail() { echo "FAIL: $*"; exit 1; }

# state.yaml field (0 if missing).
field() { /usr/bin/python3 -c "import yaml,sys; print(yaml.safe_load(open('$RUN/state.yaml')).get('$1', 0))"; }
# Steps in the replay chunk files on disk (the header's count at byte 32).
disk_steps() {
  /usr/bin/python3 - "$RUN/replay" <<'PY'
import os, struct, sys
d = sys.argv[1]
n = 0
if os.path.isdir(d):
    for f in os.listdir(d):
        if f.startswith("chunk_") and f.endswith(".drsr"):
            with open(os.path.join(d, f), "rb") as h:
                head = h.read(40)
                if len(head) == 40:
                    n += struct.unpack("<Q", head[32:40])[0]
print(n)
PY
}
# Starts the run in the background; sets PID.
start() { "${CMD[@]}" > "$TMP/out_$1.txt" 2>&1 & PID=$!; }
# Waits until session $1 is training (its "training ..." line), then a random 0..$2 s more.
started() {
  for _ in $(seq 600); do grep -q "^training " "$TMP/out_$1.txt" 2>/dev/null && break; sleep 0.1; done
  sleep "$(/usr/bin/python3 -c "import random; print(round(random.uniform(0, $2), 2))")"
}
# The resume line of a session's output.
resume_line() { grep -m1 "^resuming" "$TMP/out_$1.txt" || true; }
dropped() { resume_line "$1" | sed -n 's/.* \([0-9]*\) steps written after the checkpoint dropped.*/\1/p'; }

sessions=0
for i in 1 2 3 4; do
  start "k$i"
  sessions=$((sessions + 1))
  started "k$i" 3
  kill -9 "$PID" 2>/dev/null
  wait "$PID" 2>/dev/null
  echo "kill -9 #$i: $(tail -c 300 "$TMP/out_k$i.txt" | tr '\n' ' ' | tail -c 200)"
  [ -f "$RUN/state.yaml" ] || { echo "  (killed before the first checkpoint)"; continue; }
  disk=$(disk_steps); rs=$(field replay_steps)
  [ "$disk" -ge "$rs" ] || fail "after kill -9 #$i the replay on disk ($disk steps) is shorter than the checkpoint's ($rs)"
done

# Rerun: it must resume, drop what the checkpoint does not cover (at most one interval plus the
# chunk granularity), and leave replay and state in agreement.
cmd "$ENDLESS"
start r1
started r1 2
kill -INT "$PID"
wait "$PID"; rc=$?
cat "$TMP/out_r1.txt" | grep -E "^(resuming|run directory|stopped|SIGINT)" || true
[ "$rc" -eq 130 ] || fail "SIGINT: exit code $rc, expected 130"
grep -q "^resuming" "$TMP/out_r1.txt" || fail "the rerun after kill -9 did not resume"
d=$(dropped r1); d=${d:-0}
[ "$d" -le $((EVERY + 20)) ] || fail "the rerun dropped $d steps after the last checkpoint (interval $EVERY frames)"
stopped=$(sed -n 's/^stopped at frame \([0-9]*\).*/\1/p' "$TMP/out_r1.txt")
[ -n "$stopped" ] || fail "SIGINT: no 'stopped at frame' line"
[ "$(field frames)" -eq "$stopped" ] || fail "SIGINT: state.yaml frames $(field frames), stopped at $stopped"
[ "$(disk_steps)" -eq "$(field replay_steps)" ] || fail "SIGINT: replay on disk $(disk_steps) steps, checkpoint $(field replay_steps)"
sessions=$((sessions + 1))
stopped_int=$stopped

# SIGTERM: the same, and the next resume starts exactly where it stopped, dropping nothing.
start t1
started t1 2
kill -TERM "$PID"
wait "$PID"; rc=$?
[ "$rc" -eq 143 ] || fail "SIGTERM: exit code $rc, expected 143"
stopped=$(sed -n 's/^stopped at frame \([0-9]*\).*/\1/p' "$TMP/out_t1.txt")
grep -q "^resuming $RUN at frame $stopped_int " "$TMP/out_t1.txt" || fail "the run after SIGINT did not resume at frame $stopped_int"
[ -z "$(dropped t1)" ] || fail "the run after SIGINT dropped $(dropped t1) steps (SIGINT must lose nothing)"
sessions=$((sessions + 1))

# A final rerun to a target 200 frames on: it resumes at the SIGTERM frame with nothing dropped,
# finishes, and replay = frames + one reset observation per session that reached a checkpoint.
FINAL=$((stopped + 200))
cmd "$FINAL"
"${CMD[@]}" > "$TMP/out_end.txt" 2>&1 || { cat "$TMP/out_end.txt"; fail "the final rerun failed"; }
sessions=$((sessions + 1))
resume_line end
grep -q "^resuming $RUN at frame $stopped " "$TMP/out_end.txt" || fail "the final rerun did not resume at frame $stopped"
[ -z "$(dropped end)" ] || fail "the run after SIGTERM dropped $(dropped end) steps (SIGTERM must lose nothing)"
[ "$(field frames)" -eq "$FINAL" ] || fail "final frames $(field frames), expected $FINAL"
disk=$(disk_steps); rs=$(field replay_steps)
[ "$disk" -eq "$rs" ] || fail "final replay on disk $disk steps, checkpoint $rs"
extra=$((rs - FINAL))
[ "$extra" -ge 1 ] && [ "$extra" -le "$sessions" ] || fail "replay holds $rs steps for $FINAL frames over $sessions sessions"
ls "$RUN" "$RUN/replay" | grep -q '\.tmp$' && fail "temp files left in the run directory"
echo "fault injection: ok ($sessions sessions, replay $rs steps for $FINAL frames)"
