"""ico_learner: ICO learning (Eq. 1-2) as a node; publishes o_ico and ico_weights."""
import sys

from ..roles import IcoLearner
from .learner import LearnerNode
from .runtime import run_node


class IcoNode(LearnerNode):
    section = "ico_learner"
    output = "o_ico"

    def __init__(self, args, context=None):
        self.weight_names = None
        super().__init__("ico_learner", args, context)

    def make_learner(self, saved):
        n = self.cfg[self.section]["n_inputs"]
        self.weight_names = [f"rho_{k + 1}" for k in range(n)]
        return IcoLearner(self.cfg, rho=None if saved is None else saved["rho"])

    def active(self, obs):
        return self.learner.active(obs)

    def weights(self):
        return self.learner.rho

    def state(self):
        return {"rho": self.learner.rho}


def main(args=None):
    return run_node(IcoNode, args)


if __name__ == "__main__":
    sys.exit(main())
