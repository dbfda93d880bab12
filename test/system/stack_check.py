#!/usr/bin/python3
"""Checks a running stack (rostest): mode "full" - the simulated robot explores for ~duration s of
sim time: /cmd_vel at about 10 Hz, the tf tree map -> odom -> base_link -> velodyne complete,
the explored area growing, no collision. Mode "shadow" - the policy decides (decisions arrive) and
the command goes to its shadow topic, but nothing is ever published on /cmd_vel."""
import sys
import time
import unittest

import rospy
import rostest
import tf2_ros
from geometry_msgs.msg import Twist
from lidar_active_slam.msg import ExplorationStatus, PolicyDecision
from std_msgs.msg import String


class StackCheck(unittest.TestCase):
    def setUp(self):
        self.cmd_vel_times = []
        self.decisions = 0
        self.shadow = 0
        self.areas = []
        self.collisions = []
        rospy.Subscriber("/cmd_vel", Twist, lambda _: self.cmd_vel_times.append(rospy.get_time()))
        rospy.Subscriber("/active_slam/decision", PolicyDecision, self.on_decision)
        rospy.Subscriber("/active_slam/exploration", ExplorationStatus,
                         lambda m: self.areas.append((m.header.stamp.to_sec(), m.explored_area)))
        rospy.Subscriber("/sim/collision", String, lambda m: self.collisions.append(m.data))
        shadow_topic = rospy.get_param("~shadow_topic", "/active_slam/cmd_vel_dry_run")
        rospy.Subscriber(shadow_topic, Twist, self.on_shadow)
        self.tf_buffer = tf2_ros.Buffer()
        self.tf_listener = tf2_ros.TransformListener(self.tf_buffer)

    def on_decision(self, _):
        self.decisions += 1

    def on_shadow(self, _):
        self.shadow += 1

    def wait_sim(self, seconds):
        """Waits `seconds` of sim time from the first /clock, within ~wall_limit s of wall time."""
        wall_limit = rospy.get_param("~wall_limit", 400.0)
        wall_start = time.time()
        start = 0.0
        while not rospy.is_shutdown() and time.time() - wall_start < wall_limit:
            now = rospy.Time.now().to_sec()
            if start == 0.0:
                start = now
            elif now - start >= seconds:
                return
            time.sleep(0.1)
        self.fail("sim time did not advance %.0f s within %.0f s of wall time" % (seconds, wall_limit))

    def test_stack(self):
        mode = rospy.get_param("~mode", "full")
        duration = rospy.get_param("~duration", 60.0)
        self.wait_sim(duration)
        if mode == "shadow":
            self.assertGreater(self.decisions, 0.5 * 10 * duration * 0.5,
                               "too few decisions: %d in %.0f s" % (self.decisions, duration))
            self.assertGreater(self.shadow, 0, "the shadow command topic got nothing")
            self.assertEqual(len(self.cmd_vel_times), 0,
                             "shadow mode published /cmd_vel %d times" % len(self.cmd_vel_times))
            return
        # /cmd_vel at 10 Hz: count over the last half of the run, in sim time.
        times = [t for t in self.cmd_vel_times if t >= self.cmd_vel_times[-1] - duration / 2] \
            if self.cmd_vel_times else []
        span = times[-1] - times[0] if len(times) > 1 else 0.0
        rate = (len(times) - 1) / span if span > 0 else 0.0
        self.assertGreater(rate, 8.0, "/cmd_vel at %.1f Hz (want about 10)" % rate)
        self.assertLess(rate, 60.0, "/cmd_vel at %.1f Hz (want about 10)" % rate)
        for parent, child in (("map", "odom"), ("odom", "base_link"), ("base_link", "velodyne"),
                              ("map", "velodyne"), ("map", "world")):
            self.assertTrue(self.tf_buffer.can_transform(parent, child, rospy.Time(0),
                                                         rospy.Duration(1.0)),
                            "no tf %s -> %s" % (parent, child))
        self.assertGreater(len(self.areas), 20, "too few exploration statuses")
        first = self.areas[min(5, len(self.areas) - 1)][1]
        last = self.areas[-1][1]
        self.assertGreater(last, first, "explored area did not grow: %.1f -> %.1f m^2" % (first, last))
        self.assertEqual(self.collisions, [], "collisions: %s" % self.collisions[:3])
        rospy.loginfo("stack_check: /cmd_vel %.1f Hz, explored %.0f -> %.0f m^2, %d decisions",
                      rate, first, last, self.decisions)


if __name__ == "__main__":
    rospy.init_node("stack_check")
    rostest.rosrun("lidar_active_slam", "stack_check", StackCheck, sys.argv)
