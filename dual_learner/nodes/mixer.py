"""mixer: O_COM = zeta (O_ICO + O_RL) (Eq. 10); publishes the command of a step once it holds
every enabled learner's output stamped with that step."""
import sys

from sensor_msgs.msg import JointState

from ..roles import Mixer
from .common import STEP_QOS, SchemaNode, labelled, run_node, stamp_key


class MixerNode(SchemaNode):
    section = "mixer"

    def __init__(self, args):
        super().__init__("mixer", args)
        self.mixer = Mixer(self.cfg)
        self.need = [n for n, on in (("o_ico", self.cfg["mixer"]["use_ico"]), ("o_rl", self.cfg["mixer"]["use_rl"]))
                     if on]
        self.held = {}       # stamp -> {label: (value, active)}
        self.sent = {}       # stamp -> the command message, for re-sends
        self.cmd_pub = self.create_publisher(JointState, "command", STEP_QOS)
        for topic in self.need:
            self.create_subscription(JointState, topic, lambda m, t=topic: self.on_output(t, m), STEP_QOS)
        self.follow_run_end()

    def retune(self):
        self.mixer.retune(self.cfg)

    def on_output(self, topic, msg):
        key = stamp_key(msg.header.stamp)
        if key in self.sent:
            self.cmd_pub.publish(self.sent[key])  # a re-sent output: the same command again
            return
        d = dict(zip(msg.name, msg.position))
        if topic not in d:
            self.get_logger().error(f"malformed {topic} dropped")
            return
        slot = self.held.setdefault(key, {})
        slot[topic] = (d[topic], bool(d.get("active", 1.0)))
        if len(slot) < len(self.need):
            return
        o_ico, a_ico = slot.get("o_ico", (0.0, False))
        o_rl, a_rl = slot.get("o_rl", (0.0, False))
        cmd = labelled(msg.header.stamp, ["o_com"], [self.mixer.combine(o_ico, o_rl, a_ico, a_rl)])
        self.cmd_pub.publish(cmd)
        self.sent = {key: cmd}
        # Steps are strictly sequential: anything older than this one is done.
        self.held = {k: v for k, v in self.held.items() if k > key}


def main(args=None):
    return run_node(MixerNode, args)


if __name__ == "__main__":
    sys.exit(main())
