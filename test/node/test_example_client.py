#!/usr/bin/env python3
"""rostest: the example rospy client (examples/reach_goal_client.py) against a serving
dr_strategy node and the simulator, as a user's Python node would use them."""
import importlib.util
import os
import sys
import unittest

import rospy
import rostest
from actionlib import GoalStatus
from geometry_msgs.msg import Pose2D

HERE = os.path.dirname(os.path.realpath(__file__))
spec = importlib.util.spec_from_file_location(
    "reach_goal_client", os.path.join(HERE, "..", "..", "examples", "reach_goal_client.py"))
client = importlib.util.module_from_spec(spec)
spec.loader.exec_module(client)


class ExampleClient(unittest.TestCase):
    def test_service_reaches_or_stops_within_the_step_limit(self):
        image = client.render_goal("simulator", goal_index=1)
        self.assertEqual(image.encoding, "rgb8")
        self.assertEqual(len(image.data), image.width * image.height * 3)
        res = client.reach_by_service(image, max_steps=5, reach_distance=-1.0)
        self.assertTrue(res.success, res.message)
        self.assertEqual(res.steps, 5)
        self.assertGreaterEqual(res.landmark, 0)

    def test_action_gives_feedback_every_step(self):
        image = client.render_goal("simulator", pose=Pose2D(x=7.0, y=7.0, theta=0.0))
        feedback = []
        # Feedback and result are separate topics, and actionlib's client drops the feedback that
        # arrives after the result: with a handful of steps on a loaded machine all of it can
        # (it did at 4 steps beside an evaluation on both cores), so the goal runs 20 steps.
        state, result = client.reach_by_action(image, max_steps=20, reach_distance=-1.0, feedback=feedback.append)
        self.assertEqual(state, GoalStatus.SUCCEEDED)
        self.assertEqual(result.steps, 20)
        steps = [f.step for f in feedback]
        self.assertTrue(steps)
        self.assertEqual(steps, sorted(steps))
        self.assertLessEqual(steps[-1], 20)
        self.assertTrue(all(f.phase in ("highway", "achiever") for f in feedback))

    def test_a_pose_inside_a_wall_is_refused_with_the_reason(self):
        with self.assertRaises(RuntimeError) as e:
            client.render_goal("simulator", pose=Pose2D(x=15.0, y=2.5, theta=0.0))
        self.assertIn("inside a wall", str(e.exception))

    def test_the_command_line_runs_end_to_end(self):
        self.assertEqual(client.main(["reach_goal_client.py", "--goal-index", "0", "--max-steps", "3"]), 0)


if __name__ == "__main__":
    rospy.init_node("test_example_client", anonymous=True)
    rostest.rosrun("dr_strategy", "example_client", ExampleClient, sys.argv)
