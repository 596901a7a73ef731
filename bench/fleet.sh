#!/usr/bin/env bash
# Frames per second into the trainer with N actors (fleet.launch), the trainer's update rate and
# how the CPU time splits between the trainer, the actors and their simulators.
#   bench/fleet.sh [ACTORS] [SECONDS] [PRESET] [WORLD]    (defaults 1 120 cpu four_rooms)
# Needs a built workspace (scripts/build). Starts its own roscore on a free port; the fleet
# directory is $DRS_FLEET_DIR (default a temporary one, removed at the end). Each actor acts
# with one torch thread; the trainer with the preset's threads (TRAINER_THREADS to change).
# The window starts once every actor has finished its seed frames (acting with the policy) and
# the trainer has updated, plus 20 s.
set -uo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
N="${1:-1}" SECONDS_WINDOW="${2:-120}" PRESET="${3:-cpu}" WORLD="${4:-four_rooms}"
export PATH="/usr/bin:$PATH"
set +u
source "$ROOT/ws/devel/setup.bash"
set -u
source "$ROOT/scripts/ros_scratch.sh" /tmp/drs_fleet_bench.XXXXXX 18000
FLEET="${DRS_FLEET_DIR:-$TMP/fleet}"
roslaunch dr_strategy fleet.launch actors:="$N" preset:="$PRESET" world:="$WORLD" run:="$FLEET" \
  threads:="${TRAINER_THREADS:-0}" > "$TMP/fleet.log" 2>&1 & PIDS+=($!)
/usr/bin/python3 - "$N" "$SECONDS_WINDOW" <<'PY'
import os, sys, time
import rospy, rosnode, rosgraph
from xmlrpc.client import ServerProxy
from diagnostic_msgs.msg import DiagnosticArray

n, window = int(sys.argv[1]), float(sys.argv[2])
actors = ["/actor%d/dr_strategy" % i for i in range(n)]
latest = {}
def on_diag(msg):
    for s in msg.status:
        latest[s.name.split(":")[0]] = (s.message, {kv.key: kv.value for kv in s.values})
rospy.init_node("fleet_bench", anonymous=True)
rospy.Subscriber("/diagnostics", DiagnosticArray, on_diag)

def ready():
    t = latest.get("/trainer")
    return t and int(t[1].get("updates", "0")) > 0 and all(latest.get(a, ("",))[0] == "learning" for a in actors)
t0 = time.time()
while not ready():
    if time.time() - t0 > 900: sys.exit("the fleet did not start acting and learning within 15 minutes")
    time.sleep(1)
time.sleep(20)

hz = os.sysconf("SC_CLK_TCK")
def pid(node):
    return ServerProxy(rosnode.get_api_uri(rosgraph.Master("/fleet_bench"), node, skip_cache=True)).getPid("/bench")[2]
nodes = {"trainer": ["/trainer"], "actors (dr_strategy)": actors,
         "simulators": ["/actor%d/simulator" % i for i in range(n)]}
pids = {k: [pid(x) for x in v] for k, v in nodes.items()}
def cpu():
    out = {}
    for k, ps in pids.items():
        out[k] = 0.0
        for p in ps:
            f = open("/proc/%d/stat" % p).read().rsplit(")", 1)[1].split()
            out[k] += (int(f[11]) + int(f[12])) / hz
    return out
def snap():
    v = latest["/trainer"][1]
    return time.time(), int(v["live frames"]), int(v["updates"]), {a: int(v.get("frames from " + a, "0")) for a in actors}, cpu()
a = snap()
time.sleep(window)
b = snap()
dt = b[0] - a[0]
frames, updates = b[1] - a[1], b[2] - a[2]
print("actors=%d window_s=%.0f load_avg=%s" % (n, dt, open("/proc/loadavg").read().split()[0]))
print("frames_per_s=%.1f updates_per_s=%.3f frames_per_update=%.1f" % (frames / dt, updates / dt, frames / max(updates, 1)))
print("per actor frames/s: " + ", ".join("%s %.1f" % (x, (b[3][x] - a[3][x]) / dt) for x in actors))
print("cpu (cores): " + ", ".join("%s %.2f" % (k, (b[4][k] - a[4][k]) / dt) for k in nodes))
PY
