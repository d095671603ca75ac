"""The point mass's simulator node: the shared protocol (nodes/sim_node.py) and its state as
joint_states (position x, velocity v, effort F)."""
from sensor_msgs.msg import JointState

from dual_learner.nodes import topics
from dual_learner.nodes.messages import stamp_of
from dual_learner.nodes.sim_node import SimNode


class PointSimNode(SimNode):
    section = "point_sim"
    task = "point"

    def make_state_publishers(self):
        self.js_pub = topics.publisher(self, "joint_states")

    def trace_row(self):
        x, v = self.sim.state
        return [self.sim.total * self.sim.p["dt"], x, v, 0.0]

    def applied(self, value):
        return self.sim.force(value)

    def publish_state(self, key):
        x, v = self.sim.state
        js = JointState(name=["mass"], position=[float(x)], velocity=[float(v)],
                        effort=[float(self.sim.force(self.command))])
        js.header.stamp = stamp_of(key)
        self.js_pub.publish(js)
