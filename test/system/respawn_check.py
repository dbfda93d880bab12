#!/usr/bin/python3
"""Kills each node of the running simulated stack in turn (SIGKILL: no chance to save or say
goodbye) and checks that roslaunch's respawn brings the stack back (rostest, respawn.test):

- the killed node is back (a new pid) and publishes again;
- /cmd_vel flows at about 10 Hz again, and the robot is driven (a non-zero command), within
  `recovery_bound` s of wall time of the kill;
- every other node kept its pid: nothing downstream died of it;
- what a node must keep, it kept: frames_node its map -> odom, lio_node its odom frame (its pose
  against the ground truth no worse than before by more than `lio_error_margin` m plus what the
  robot moved while no lio_node ran), occupancy_node
  its map (the explored area at least what its last autosave held);
- the explored area at the end is larger than before the first kill, and no collision.

Why `recovery_bound` (10 s of wall time by default): roslaunch restarts a node `respawn_delay`
(1 s) after it died and polls every 0.1 s; a node starts in well under 1 s on an idle machine;
lio_node then needs `init_duration` (0.5 s) of IMU at rest, and frontier_node replans at 2 Hz. That
is about 3 s; the rest is room for the two shared cores of CI, where everything runs 2-3 x slower.
"""
import math
import os
import signal
import sys
import threading
import time
import unittest
import xmlrpc.client

import rosgraph
import rosnode
import rospy
import rostest
from geometry_msgs.msg import Twist
from lidar_active_slam.msg import ExplorationStatus, PolicyDecision
from nav_msgs.msg import OccupancyGrid, Odometry
from sensor_msgs.msg import Image
from std_msgs.msg import String
from tf2_msgs.msg import TFMessage

NAME = "/respawn_check"


def yaw_of(q):
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


class Topic:
    """Wall times of the messages on one topic (and the latest message)."""

    def __init__(self):
        self.lock = threading.Lock()
        self.wall = []
        self.last = None

    def add(self, msg):
        with self.lock:
            self.wall.append(time.time())
            self.last = msg

    def since(self, wall):
        with self.lock:
            return [t for t in self.wall if t >= wall]


class RespawnCheck(unittest.TestCase):
    def setUp(self):
        self.master = rosgraph.Master(NAME)
        self.topics = {}
        for topic, kind in (("/lio/odometry", Odometry), ("/active_slam/depth_image", Image),
                            ("/active_slam/decision", PolicyDecision),
                            ("/map", OccupancyGrid), ("/active_slam/exploration", ExplorationStatus),
                            ("/tf_static", TFMessage)):
            self.topics[topic] = Topic()
            rospy.Subscriber(topic, kind, self.topics[topic].add)
        self.lock = threading.Lock()
        self.cmd = []  # (wall, sim, moving)
        self.areas = []  # (wall, explored m^2)
        self.truth = []  # (stamp, x, y)
        self.lio_errors = []  # (wall, m)
        self.lio_truth = []  # (wall, x, y): the ground truth where each LIO pose was
        self.anchors = []  # (wall, x, y, yaw) of map -> odom on /tf_static
        self.collisions = []
        rospy.Subscriber("/cmd_vel", Twist, self.on_cmd)
        rospy.Subscriber("/active_slam/exploration", ExplorationStatus, self.on_status)
        rospy.Subscriber("/ground_truth/odom", Odometry, self.on_truth)
        rospy.Subscriber("/lio/odometry", Odometry, self.on_lio)
        rospy.Subscriber("/tf_static", TFMessage, self.on_tf_static)
        rospy.Subscriber("/sim/collision", String, lambda m: self.collisions.append(m.data))
        self.bound = rospy.get_param("~recovery_bound", 10.0)
        self.lio_margin = rospy.get_param("~lio_error_margin", 0.5)
        self.autosave = rospy.get_param("/occupancy_node/autosave_period", 10.0)
        # How long the stack may take to come up and drive before the first kill: a precondition,
        # not a check (the sanitized run, make test SANITIZE=1, gives it longer).
        self.startup_timeout = rospy.get_param("~startup_timeout", 120.0)
        # With the learned policy the robot may stand (the safety filter stops it where the shipped
        # policy keeps pushing into an obstacle): then the decisions tell that the stack is back.
        self.require_motion = rospy.get_param("~require_motion", True)

    # ---- callbacks
    def on_cmd(self, msg):
        moving = abs(msg.linear.x) > 1e-3 or abs(msg.angular.z) > 1e-3
        with self.lock:
            self.cmd.append((time.time(), rospy.get_time(), moving))

    def on_status(self, msg):
        with self.lock:
            self.areas.append((time.time(), msg.explored_area))

    def on_truth(self, msg):
        p = msg.pose.pose.position
        with self.lock:
            self.truth.append((msg.header.stamp.to_sec(), p.x, p.y))
            del self.truth[:-200]

    def on_tf_static(self, msg):
        for t in msg.transforms:
            if t.header.frame_id == "map" and t.child_frame_id == "odom":
                r = t.transform
                with self.lock:
                    self.anchors.append((time.time(), r.translation.x, r.translation.y,
                                         yaw_of(r.rotation)))

    def on_lio(self, msg):
        # The LIO pose against the ground truth at the same stamp, through map -> odom.
        stamp = msg.header.stamp.to_sec()
        with self.lock:
            if not self.anchors or not self.truth:
                return
            _, ax, ay, ayaw = self.anchors[-1]
            nearest = min(self.truth, key=lambda s: abs(s[0] - stamp))
        if abs(nearest[0] - stamp) > 0.03:
            return
        p = msg.pose.pose.position
        c, s = math.cos(ayaw), math.sin(ayaw)
        x = ax + c * p.x - s * p.y
        y = ay + s * p.x + c * p.y
        with self.lock:
            self.lio_errors.append((time.time(), math.hypot(x - nearest[1], y - nearest[2])))
            self.lio_truth.append((time.time(), nearest[1], nearest[2]))
            del self.lio_truth[:-400]

    # ---- the graph
    def pid_of(self, node):
        try:
            uri = rosnode.get_api_uri(self.master, node, skip_cache=True)
            if not uri:
                return None
            code, _, pid = xmlrpc.client.ServerProxy(uri).getPid(NAME)
            return pid if code == 1 else None
        except Exception:  # the node is dead, or not registered again yet
            return None

    def pids(self):
        out = {}
        for node in rosnode.get_node_names():
            if node == NAME:
                continue
            pid = self.pid_of(node)
            if pid is not None:
                out[node] = pid
        return out

    # ---- helpers
    def wait_for(self, what, condition, seconds):
        deadline = time.time() + seconds
        while not rospy.is_shutdown() and time.time() < deadline:
            if condition():
                return True
            time.sleep(0.05)
        self.fail("%s: not within %.0f s" % (what, seconds))

    def cmd_flowing(self, after):
        """/cmd_vel at >= 8 Hz over the last second of sim time, and (with ~require_motion) a
        command that moves the robot since wall time `after`."""
        with self.lock:
            cmd = list(self.cmd)
        if not cmd:
            return False
        now_sim = rospy.get_time()
        recent = [c for c in cmd if c[1] >= now_sim - 1.0 and c[0] >= after]
        moving = any(c[2] for c in cmd if c[0] >= after) or not self.require_motion
        return len(recent) >= 8 and moving

    def area_at(self, wall):
        with self.lock:
            before = [a for t, a in self.areas if t <= wall]
        return before[-1] if before else 0.0

    # ---- the test
    def test_every_node_comes_back(self):
        # rostest's retry (respawn.test) tears the stack down and launches it again after a
        # failure, in the same rostest process (our parent): the earlier attempts' reasons are kept
        # in a file named after it, and printed; a collision is never retried away, it fails every
        # later attempt too.
        attempts = "/tmp/lidar_active_slam_respawn_check.%d.attempts" % os.getppid()
        earlier = []
        if os.path.exists(attempts):
            with open(attempts) as handle:
                earlier = [line.strip() for line in handle if line.strip()]
        for reason in earlier:
            print("respawn_check: an earlier attempt failed: %s" % reason)
            rospy.logwarn("respawn_check: an earlier attempt failed: %s", reason)
        self.assertFalse([r for r in earlier if "collisions:" in r],
                         "an earlier attempt saw a collision: %s" % earlier)
        try:
            self.check_every_node_comes_back()
        except AssertionError as error:
            with open(attempts, "a") as handle:
                handle.write(" ".join(str(error).split())[:400] + "\n")
            raise

    def check_every_node_comes_back(self):
        # The stack is up: LIO tracking, the map growing, the frontier planner driving.
        self.wait_for("the stack driving", lambda: self.cmd_flowing(0.0) and
                      len(self.lio_errors) > 20 and self.area_at(time.time()) > 0.0,
                      self.startup_timeout)
        time.sleep(3.0)
        first_area = self.area_at(time.time())
        victims = rospy.get_param("~victims")
        before = self.pids()
        for victim in victims:
            self.assertIn(victim, before, "no %s in the stack (nodes: %s)" % (victim, before))
        report = []
        for victim in victims:
            with self.lock:
                lio_before = self.lio_errors[-1][1] if self.lio_errors else float("nan")
                anchor_before = self.anchors[-1][1:] if self.anchors else None
            killed = time.time()
            area_kept = self.area_at(killed - self.autosave - 1.0)
            os.kill(before[victim], signal.SIGKILL)
            self.wait_for("%s back with a new pid" % victim,
                          lambda: self.pid_of(victim) not in (None, before[victim]),
                          self.bound)
            respawned = time.time()
            outputs = {"/lio_node": "/lio/odometry", "/depth_image_node": "/active_slam/depth_image",
                       "/policy_node": "/active_slam/decision",
                       "/occupancy_node": "/active_slam/exploration", "/frames_node": "/tf_static",
                       "/robot_state_publisher": "/tf_static"}
            if victim in outputs:
                topic = self.topics[outputs[victim]]
                self.wait_for("%s publishing %s again" % (victim, outputs[victim]),
                              lambda: len(topic.since(respawned)) > 0,
                              self.bound - (respawned - killed))
            if victim == "/monitor_node":
                # It has taken over the trajectories the killed instance was streaming.
                self.wait_for("monitor_node streaming again", lambda: str(self.pid_of(victim)) in
                              rospy.get_param("/monitor_node/trajectory_stream", ""),
                              self.bound - (respawned - killed))
            self.wait_for("/cmd_vel at 10 Hz and driving after %s's restart" % victim,
                          lambda: self.cmd_flowing(respawned), self.bound - (time.time() - killed))
            recovered = time.time() - killed
            now = self.pids()
            for node, pid in before.items():
                if node != victim:
                    self.assertEqual(now.get(node), pid,
                                     "%s died or restarted when %s was killed" % (node, victim))
            self.assertNotEqual(now.get(victim), before[victim])
            before = now
            detail = ""
            if victim == "/frames_node":
                with self.lock:
                    anchor_after = self.anchors[-1][1:]
                self.assertIsNotNone(anchor_before)
                for a, b in zip(anchor_before, anchor_after):
                    self.assertAlmostEqual(a, b, places=3, msg="map -> odom moved in the restart")
                detail = "map -> odom kept"
            if victim == "/occupancy_node":
                with self.lock:
                    after = [a for t, a in self.areas if t >= respawned]
                self.assertGreaterEqual(after[0], 0.95 * area_kept,
                                        "the map was lost: %.0f m^2 after, %.0f saved" %
                                        (after[0], area_kept))
                detail = "explored %.0f m^2 on return (last autosave held >= %.0f)" % (
                    after[0], area_kept)
            if victim == "/lio_node":
                time.sleep(2.0)  # a few sweeps into the new odometry
                with self.lock:
                    errors = [e for t, e in self.lio_errors if t >= respawned]
                self.assertTrue(errors, "no LIO pose against the ground truth after the restart")
                # The new lio_node resumes from the last pose the killed one published: what the
                # robot moved in between (braking from its speed once the planner saw odometry go
                # stale) no LIO saw, so it adds to the error; the margin is on top of that.
                with self.lock:
                    last = [q for q in self.lio_truth if q[0] < killed]
                    first = [q for q in self.lio_truth if q[0] >= respawned]
                blind = (math.hypot(first[0][1] - last[-1][1], first[0][2] - last[-1][2])
                         if last and first else 0.0)
                self.assertLess(errors[-1], lio_before + blind + self.lio_margin,
                                "LIO came back %.2f m off the ground truth (%.2f before, the robot "
                                "moved %.2f m with no LIO)" % (errors[-1], lio_before, blind))
                detail = ("LIO off the ground truth %.2f m before, %.2f m after (%.2f m moved "
                          "blind)" % (lio_before, errors[-1], blind))
            report.append("%s back in %.1f s %s" % (victim, recovered, detail))
            rospy.loginfo("respawn_check: %s", report[-1])
            time.sleep(2.0)
        last_area = self.area_at(time.time())
        if rospy.get_param("~area_must_grow", True):
            self.assertGreater(last_area, first_area, "the explored area did not grow: %.0f -> %.0f" %
                               (first_area, last_area))
        self.assertEqual(self.collisions, [], "collisions: %s" % self.collisions[:3])
        rospy.loginfo("respawn_check: explored %.0f -> %.0f m^2; %s", first_area, last_area,
                      "; ".join(report))
        print("respawn_check: explored %.0f -> %.0f m^2; %s" % (first_area, last_area,
                                                                 "; ".join(report)))


if __name__ == "__main__":
    rospy.init_node(NAME[1:])
    rostest.rosrun("lidar_active_slam", "respawn_check", RespawnCheck, sys.argv)
