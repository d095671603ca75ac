"""cartpole_sim: the cart-pole of Sec. 5.1 as a node (the protocol in nodes/sim_node.py); its state
goes out as joint_states (cart: x, x_dot, force; pole: theta, theta_dot)."""
from sensor_msgs.msg import JointState

from ...nodes import topics
from ...nodes.messages import Template
from ...nodes.sim_node import SimNode
from ...packing import DT


class CartPoleSimNode(SimNode):
    section = "cartpole_sim"
    task = "cartpole"

    def make_state_publishers(self):
        self.js_pub = topics.publisher(self, "joint_states")
        return [self.js_pub]

    def trace_row(self):
        x, xd, th, thd = self.sim.state
        return [self.sim.steps * self.sim.P[DT], x, xd, th, thd, 0.0]

    def applied(self, value):
        return self.sim.force(value)

    def publish_state(self, key):
        x, xd, th, thd = self.sim.state
        self.js_pub.publish(JOINTS.encode(key, (x, th), (xd, thd), (self.sim.force(self.command), 0.0)))


# joint_states as serialised bytes (messages.Template): cart and pole, positions, velocities, efforts.
JOINT_NAMES = ("cart", "pole")
JOINTS = Template(JointState(name=list(JOINT_NAMES)), [("position", 2, "<f8"), ("velocity", 2, "<f8"),
                                                      ("effort", 2, "<f8")])

