"""The cart-pole simulator role (Sec. 5.1), one step at a time, without ROS: the node wraps it."""
import numpy as np

from ... import slots as S
from ...packing import pack, pack_vector
from ..common import Observation, PlantRole
from .dynamics import RULE_SECOND_SUCCESS, pack_plant, plant_params, reflex, step, trial_result
from .kernel import initial_velocities, observe
from .kernel import input_scales as _scales


class CartPoleSim(PlantRole):
    """Trials from one initial condition until success or the trial limit (Sec. 5.1)."""

    def __init__(self, cfg):
        self.pk = pack(cfg)
        self.P = self.pk.P
        self.C = pack_plant(cfg)
        self.plant = plant_params(self.C)
        self.seed = cfg["cartpole_sim"]["seed"]
        self.run = cfg["cartpole_sim"]["run"]
        self.max_steps = int(self.C[S.C_MAX_STEPS])
        self.max_trials = int(self.C[S.C_MAX_TRIALS])
        self.two_trial = self.C[S.C_TWO_TRIAL] != 0.0
        self.for_good = int(self.C[S.C_TWO_TRIAL]) == RULE_SECOND_SUCCESS
        self.total = 0
        self.trial = 0
        self.checking = False
        self.done = False
        self.status = None
        self.trial_log = []
        self._start_trial()

    def _start_trial(self):
        xd, thd = initial_velocities(self.C, self.seed, self.run, self.trial)
        self.obs_trial = self.trial  # the trial's index on all its observations, the last included
        self.state = (self.C[S.C_INIT_X], xd, self.C[S.C_INIT_TH], thd)
        self.steps = 0
        self.reward = 0.0
        self.first = True
        self.terminal = False
        self.last = False

    def observation(self):
        raw, sc = np.empty(4), np.empty(4)
        x, xd, th, thd = self.state
        observe(x, xd, th, thd, self.C, raw, sc)
        x0 = np.array([reflex(x, th, self.C[S.C_REF_X], self.C[S.C_REF_TH])])
        return Observation(raw, sc, x0, self.reward, self.first, self.terminal, self.last, self.checking,
                           self.obs_trial, self.total)

    def force(self, o_com):
        return self.C[S.C_GAIN] * o_com

    def advance(self, F):
        x, xd, th, thd, R, fail, fin = step(*self.state, F, self.plant, True)
        self.state = (x, xd, th, thd)
        return R, fail, fin

    def finish(self, ok, reason):
        summary = {"trial": self.trial, "steps": self.steps, "success": ok, "reason": reason,
                   "check_trial": self.checking, "total_steps": self.total}
        self.trial_log.append(summary)
        self.trial += 1
        status, self.checking = trial_result(reason == "diverged", ok, self.checking, self.two_trial,
                                             self.for_good, self.trial, self.max_trials)
        self.settle(status)
        return summary


def input_scales(cfg, raw):
    """The divisors of a learner's inputs: 1 for raw states, else the scaling ranges."""
    out = np.empty(4)
    _scales(pack_vector(cfg, "C"), raw, out)
    return out
