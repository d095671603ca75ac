"""gym_sim: any Gymnasium environment as the plant of a node graph (`task_sim gym`; the protocol in
nodes/sim_node.py). Its whole observation goes out as joint_states: joints obs0 ... and the
applied action."""
from sensor_msgs.msg import JointState

from ...nodes import topics
from ...nodes.messages import stamp_of
from ...nodes.parameters import ParamError
from ...nodes.sim_node import SimNode
from ...param_spec import ConfigError


class GymSimNode(SimNode):
    section = "gym_sim"
    task = "gym"

    def make_sim(self):
        try:
            return super().make_sim()
        except ConfigError as exc:  # a bad id, a missing package, a mapping that does not fit: one line
            raise ParamError(str(exc)) from None

    def make_state_publishers(self):
        self.js_pub = topics.publisher(self, "joint_states")
        self.joint_names = [f"obs{i}" for i in range(len(self.sim.o))] + ["action"]
        return [self.js_pub]

    def trace_row(self):
        return [self.sim.steps * self.cfg["gym_sim"]["dt"], *self.sim.o, 0.0]

    def applied(self, value):
        return self.sim.force(value)

    def publish_state(self, key):
        js = JointState(name=self.joint_names, position=[*map(float, self.sim.o), self.sim.force(self.command)])
        js.header.stamp = stamp_of(key)
        self.js_pub.publish(js)
