"""actor_critic: the actor-critic learner (Eq. 3-9) as a node; publishes o_rl and rl_weights.
Sequential combination: at the switch it waits for ICO's weights of the trial before (ico_weights)
and starts from them. Adaptive combination: o_rl also carries the step's TD error, and is sent for a
trial's last observation too, for the mixer's output weights."""
import sys

from ..roles import ActorCritic
from . import topics
from .learner import LearnerNode
from .messages import stamp_key
from .runtime import run_node


class ActorCriticNode(LearnerNode):
    section = "actor_critic"
    output = "o_rl"

    def __init__(self, args, context=None):
        super().__init__("actor_critic", args, context)
        self.trial_end = None   # stamp key of the last trial-end observation
        self.ico_rho = {}       # stamp key -> ICO's weights at that trial end
        self.pending = None     # the switch's observation, until ICO's weights arrive
        if self.learner.handover.sequential:
            topics.subscription(self, "ico_weights", self.on_ico_weights)

    def ready(self, obs, key, raw):
        if obs.last:
            self.trial_end = key
        if not self.learner.takes_over(obs):
            return True
        rho = self.ico_rho.get(self.trial_end)
        if rho is None:
            self.pending = raw
            return False
        self.learner.take_ico_weights(rho)
        self.ico_rho.clear()
        return True

    def on_ico_weights(self, msg):
        if self.learner.handover.done:
            return
        self.ico_rho[stamp_key(msg.header.stamp)] = list(msg.position)
        if self.pending is not None:
            m, self.pending = self.pending, None
            self.on_observation(m)

    def output_bytes(self, key, o, obs):
        if not self.adaptive:
            return super().output_bytes(key, o, obs)
        return self.out_layout.encode(key, (o, float(self.active(obs)), self.learner.delta))

    def last_output(self, key, obs):
        return self.output_bytes(key, 0.0, obs) if self.adaptive else None

    def make_learner(self, saved):
        n = self.cfg[self.section]["n_inputs"]
        self.weight_names = [f"w_{k + 1}" for k in range(n)]
        if saved is None:
            return ActorCritic(self.cfg)
        return ActorCritic(self.cfg, w=saved["w"], v=saved["v"], s=float(saved["s"]),
                           arrivals=int(saved["arrivals"]) if "arrivals" in saved else 0, added=saved.get("added"))

    def active(self, obs):
        return self.learner.active(obs)

    def weights(self):
        return self.learner.w

    def state(self):
        return {"w": self.learner.w, "v": self.learner.v, "s": self.learner.s, "arrivals": self.learner.arrivals,
                "added": self.learner.added}


def main(args=None):
    return run_node(ActorCriticNode, args)


if __name__ == "__main__":
    sys.exit(main())
