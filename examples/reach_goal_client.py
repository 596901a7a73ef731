#!/usr/bin/env python3
"""A rospy client of dr_strategy, written as a user's node would be.

Renders a goal image with the simulator's ~render_goal (a goal of the world's set, or any pose)
and asks a serving dr_strategy node to reach it, through the reach_goal_image service or the
actionlib action of the same name (with feedback every step).

    rosrun dr_strategy reach_goal_client.py --goal-index 1
    rosrun dr_strategy reach_goal_client.py --x 20 --y 5 --action --max-steps 200

Needs python3-rospy, python3-actionlib, python3-sensor-msgs and python3-geometry-msgs
(scripts/setup installs them) and the package's messages (source ws/devel/setup.bash).
"""
import argparse
import sys

import actionlib
import rospy
from geometry_msgs.msg import Pose2D

from dr_strategy.msg import ReachGoalImageAction, ReachGoalImageGoal
from dr_strategy.srv import ReachGoalImage, ReachGoalImageRequest, RenderGoal, RenderGoalRequest


def render_goal(simulator="simulator", goal_index=-1, pose=None, timeout=30.0):
    """The goal image (sensor_msgs/Image) of goal `goal_index`, or at `pose` (Pose2D) if -1.

    Raises RuntimeError with the simulator's reason if it refuses (e.g. a pose inside a wall).
    """
    name = "/%s/render_goal" % simulator.strip("/")
    rospy.wait_for_service(name, timeout)
    req = RenderGoalRequest(goal_index=goal_index, pose=pose or Pose2D())
    res = rospy.ServiceProxy(name, RenderGoal)(req)
    if not res.success:
        raise RuntimeError("render_goal refused: " + res.message)
    return res.image


def reach_by_service(image, max_steps=0, reach_distance=0.0, timeout=30.0):
    """Calls the reach_goal_image service; returns its response (success, reached, steps, ...)."""
    rospy.wait_for_service("reach_goal_image", timeout)
    req = ReachGoalImageRequest(goal=image, max_steps=max_steps, reach_distance=reach_distance)
    return rospy.ServiceProxy("reach_goal_image", ReachGoalImage)(req)


def reach_by_action(image, max_steps=0, reach_distance=0.0, feedback=None, timeout=30.0):
    """Sends the reach_goal_image action goal and waits; returns (goal state, result).

    `feedback(msg)` is called with every feedback message (phase, step, landmark, distance, pose)
    that arrives before the result: feedback and result travel on separate topics, and actionlib's
    client drops feedback that comes after the result, so the last steps' may be missing.
    """
    client = actionlib.SimpleActionClient("reach_goal_image", ReachGoalImageAction)
    if not client.wait_for_server(rospy.Duration(timeout)):
        raise RuntimeError("no reach_goal_image action server within %.0f s" % timeout)
    goal = ReachGoalImageGoal(goal=image, max_steps=max_steps, reach_distance=reach_distance)
    client.send_goal(goal, feedback_cb=feedback)
    client.wait_for_result()
    return client.get_state(), client.get_result()


def main(argv):
    p = argparse.ArgumentParser(description="Render a goal image and ask dr_strategy to reach it.")
    p.add_argument("--simulator", default="simulator", help="namespace of the simulator's services")
    p.add_argument("--goal-index", type=int, default=-1, help="a goal of the world's set (-1: --x/--y/--yaw)")
    p.add_argument("--x", type=float, default=0.0)
    p.add_argument("--y", type=float, default=0.0)
    p.add_argument("--yaw", type=float, default=0.0, help="radians")
    p.add_argument("--max-steps", type=int, default=0, help="0: the node's default")
    p.add_argument("--action", action="store_true", help="use the action (feedback every step)")
    args = p.parse_args(rospy.myargv(argv)[1:])
    if not rospy.core.is_initialized():
        rospy.init_node("reach_goal_client", anonymous=True)
    try:
        image = render_goal(args.simulator, args.goal_index, Pose2D(x=args.x, y=args.y, theta=args.yaw))
    except RuntimeError as e:
        print(e, file=sys.stderr)
        return 1
    if args.action:
        state, result = reach_by_action(
            image, args.max_steps,
            feedback=lambda f: print("step %d %s landmark %d distance %.3f" % (f.step, f.phase, f.landmark, f.distance)))
        print("action state %d: reached=%s steps=%d landmark=%d switch_step=%d distance=%.3f %s" % (
            state, result.reached, result.steps, result.landmark, result.switch_step, result.distance, result.message))
        return 0
    res = reach_by_service(image, args.max_steps)
    if not res.success:
        print("refused: " + res.message, file=sys.stderr)
        return 1
    print("reached=%s steps=%d landmark=%d switch_step=%d distance=%.3f" % (
        res.reached, res.steps, res.landmark, res.switch_step, res.distance))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
