"""mixer: O_COM = zeta (O_ICO + O_RL) (Eq. 10); publishes the command of a step once it holds
every enabled learner's output stamped with that step. Adaptive combination: O_COM = zeta_ICO
O_ICO + zeta_RL O_RL, the weights learned from each observation (its reward and reflexes) and the
actor-critic's TD error, published at every trial end on mixer_weights."""
import sys

from ..roles import Mixer
from . import topics
from .messages import COMMAND, ObservationReader, labelled, layout, output_names, read_labelled, stamp_of
from .parameters import SchemaNode
from .runtime import run_node


class MixerNode(SchemaNode):
    section = "mixer"

    def __init__(self, args, context=None):
        super().__init__("mixer", args, context)
        self.mixer = Mixer(self.cfg)
        self.need = [n for n, on in (("o_ico", self.cfg["mixer"]["use_ico"]), ("o_rl", self.cfg["mixer"]["use_rl"]))
                     if on]
        self.held = {}       # stamp -> {label: (value, active, delta) or the Observation}
        self.sent = {}       # stamp -> the command message (None: a trial's end), for re-sends
        self.checked = False
        self.cmd_pub = topics.publisher(self, "command")
        self.cmd_layout = layout(COMMAND)
        # The layouts the learners send (messages.Layout); another is read by its names.
        self.layouts = {t: layout(output_names(t, self.mixer.adaptive)) for t in ("o_ico", "o_rl")}
        for topic in self.need:
            topics.subscription(self, topic, lambda m, t=topic: self.on_output(t, m), raw=True)
        if self.mixer.adaptive:
            self.reader = ObservationReader(self.cfg["ico_learner"]["n_inputs"])
            self.z_pub = topics.publisher(self, "mixer_weights")
            topics.subscription(self, "observation", lambda m: self.on_output("observation", m), raw=True)
        self.follow_run_end()

    def retune(self):
        self.mixer.retune(self.cfg)

    def check_switches(self):
        """Once, at the first output: a learner this mixer leaves out must not be running (a -p of
        use_ico or use_rl given to some nodes only would make the graph learn what it does not do)."""
        self.checked = True
        for topic, flag in (("o_ico", "use_ico"), ("o_rl", "use_rl")):
            if not self.cfg["mixer"][flag] and self.count_publishers(self.resolve_topic_name(topic)):
                self.get_logger().warning(
                    f"{topic} has a publisher, but this mixer runs with {flag} false and leaves it out: every "
                    f"node of the graph needs the same {flag} (-p {flag}:=false on each, a /** entry in a "
                    f"--params-file given to each, or the launch argument {flag}:=false)")

    def on_output(self, topic, raw):
        """raw: a learner's serialised output or the observation (messages.Layout)."""
        if not self.checked:
            self.check_switches()
        try:
            if topic == "observation":
                key, got = self.reader.read(raw)
            else:
                key, names, values = read_labelled(raw, self.layouts[topic])
                d = dict(zip(names, values.tolist()))
                if topic not in d:
                    raise ValueError(f"no entry {topic}")
                got = (d[topic], bool(d.get("active", 1.0)), d.get("delta", 0.0))
        except ValueError as exc:
            self.get_logger().error(f"malformed {topic} dropped: {exc}")
            return
        if key in self.sent:
            if self.sent[key] is not None:
                self.cmd_pub.publish(self.sent[key])  # a re-sent output: the same command again
            return
        slot = self.held.setdefault(key, {})
        slot[topic] = got
        obs = slot.get("observation")
        if self.mixer.adaptive:
            # The update from this observation (and the TD error of the step into it) comes before
            # the step's own command, as in the engine; a trial's end has no command.
            if obs is None or "o_rl" not in slot or (not obs.last and len(slot) < len(self.need) + 1):
                return
            self.mixer.adapt(obs, slot["o_rl"][2])
            if obs.last:
                self.z_pub.publish(labelled(stamp_of(key), ["zeta_ico", "zeta_rl"], self.mixer.zeta))
                self._done(key, None)
                return
        elif len(slot) < len(self.need):
            return
        o_ico, a_ico, _ = slot.get("o_ico", (0.0, False, 0.0))
        o_rl, a_rl, _ = slot.get("o_rl", (0.0, False, 0.0))
        cmd = self.cmd_layout.encode(key, (self.mixer.combine(o_ico, o_rl, a_ico, a_rl, obs is not None and obs.check),))
        self.cmd_pub.publish(cmd)
        self._done(key, cmd)

    def _done(self, key, cmd):
        self.sent = {key: cmd}
        # Steps are strictly sequential: anything older than this one is done.
        self.held = {k: v for k, v in self.held.items() if k > key}


def main(args=None):
    return run_node(MixerNode, args)


if __name__ == "__main__":
    sys.exit(main())
