"""actor_critic: the actor-critic learner (Eq. 3-9) as a node; publishes o_rl and rl_weights."""
import sys

from ..roles import ActorCritic
from .common import run_node
from .learner import LearnerNode


class ActorCriticNode(LearnerNode):
    section = "actor_critic"
    output = "o_rl"

    def __init__(self, args):
        super().__init__("actor_critic", args)

    def make_learner(self, saved):
        n = self.cfg[self.section]["n_inputs"]
        self.weight_names = [f"w_{k + 1}" for k in range(n)]
        if saved is None:
            return ActorCritic(self.cfg)
        return ActorCritic(self.cfg, w=saved["w"], v=saved["v"], s=float(saved["s"]),
                           arrivals=int(saved["arrivals"]) if "arrivals" in saved else 0)

    def active(self, obs):
        return obs.trial >= self.learner.start

    def weights(self):
        return self.learner.w

    def state(self):
        return {"w": self.learner.w, "v": self.learner.v, "s": self.learner.s, "arrivals": self.learner.arrivals}


def main(args=None):
    return run_node(ActorCriticNode, args)


if __name__ == "__main__":
    sys.exit(main())
