"""The double pole as a node (`task_sim double_pole`; the protocol in nodes/sim_node.py); its state
goes out as joint_states (cart: x, x_dot, force; pole1, pole2: theta, theta_dot)."""
from sensor_msgs.msg import JointState

from ...nodes import topics
from ...nodes.messages import Template
from ...nodes.sim_node import SimNode
from .dynamics import DT


class DoublePoleSimNode(SimNode):
    section = "double_pole_sim"
    task = "double_pole"

    def make_state_publishers(self):
        self.js_pub = topics.publisher(self, "joint_states")
        return [self.js_pub]

    def trace_row(self):
        x, xd, t1, t1d, t2, t2d = self.sim.state
        return [self.sim.steps * self.sim.D[DT], x, xd, t1, t1d, t2, t2d, 0.0]

    def applied(self, value):
        return self.sim.force(value)

    def publish_state(self, key):
        x, xd, t1, t1d, t2, t2d = self.sim.state
        self.js_pub.publish(JOINTS.encode(key, (x, t1, t2), (xd, t1d, t2d), (self.sim.force(self.command), 0.0, 0.0)))


JOINTS = Template(JointState(name=["cart", "pole1", "pole2"]), [("position", 3, "<f8"), ("velocity", 3, "<f8"),
                                                              ("effort", 3, "<f8")])
