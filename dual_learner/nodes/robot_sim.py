"""robot_sim: the mobile robot of Sec. 5.2 in pymunk as a node (the protocol in sim_node.py). Its
state goes out as odom (nav_msgs/Odometry: pose in the arena frame `odom`, forward speed and yaw
rate in `base_link`) and ir (sensor_msgs/LaserScan in `base_link`, 8 rays from the front clockwise:
ranges from the centre in m, the body's radius plus the distance beyond it, inf where nothing is
within ir_range; intensities hold the readings on [-1, 1])."""
import math
import sys

from nav_msgs.msg import Odometry
from sensor_msgs.msg import LaserScan

from ..tasks.robot.sim import RobotSim
from .common import STEP_QOS, run_node
from .sim_node import SimNode


class RobotSimNode(SimNode):
    section = "robot_sim"
    task = "robot"
    trace_all_trials = True

    def make_sim(self):
        return RobotSim(self.cfg)

    def make_state_publishers(self):
        self.odom_pub = self.create_publisher(Odometry, "odom", STEP_QOS)
        self.ir_pub = self.create_publisher(LaserScan, "ir", STEP_QOS)

    def trace_row(self):
        """(trial, check trial, t, x, y, heading, phi_G, phi_B, u) of every step of every trial."""
        x, y, a = self.sim.pose
        return [self.sim.obs_trial, float(self.sim.checking), self.sim.steps * self.sim.dt, x, y, a,
                self.sim.raw[0], self.sim.raw[1], 0.0]

    def applied(self, value):
        return value

    def publish_state(self, st):
        x, y, a = self.sim.pose
        v, om = self.sim.velocity(self.command) if math.isfinite(self.command) else (0.0, 0.0)
        od = Odometry()
        od.header.stamp = st
        od.header.frame_id = "odom"
        od.child_frame_id = "base_link"
        od.pose.pose.position.x = float(x)
        od.pose.pose.position.y = float(y)
        od.pose.pose.orientation.z = math.sin(0.5 * a)
        od.pose.pose.orientation.w = math.cos(0.5 * a)
        od.twist.twist.linear.x = float(v)
        od.twist.twist.angular.z = float(om)
        self.odom_pub.publish(od)
        readings, dists = self.sim.ir()
        scan = LaserScan()
        scan.header.stamp = st
        scan.header.frame_id = "base_link"
        scan.angle_min = 0.0
        scan.angle_increment = -math.pi / 4  # clockwise: front, front-right, right, ...
        scan.angle_max = -7 * math.pi / 4
        # Ranges from the frame's origin (the body's centre), as RViz draws them: the body's radius
        # plus the distance beyond the body; the sensors see from the body's surface outwards.
        r = float(self.sim.shape.radius)
        scan.range_min = r
        scan.range_max = r + float(self.sim.ir_range)
        scan.ranges = [r + float(d) for d in dists]
        scan.intensities = [float(r) for r in readings]
        self.ir_pub.publish(scan)


def main(args=None):
    return run_node(RobotSimNode, args)


if __name__ == "__main__":
    sys.exit(main())
