"""The double pole's simulator role, one step at a time, without ROS: the node wraps it. It calls
the kernel's functions in the kernel's order, so that the graph equals the engine bit for bit."""
import numpy as np

from ..common import Observation, PlantRole
from . import dynamics as dp
from .dynamics import N_STATE, pack_plant, plant_params, step
from .kernel import initial_state, observe
from .kernel import input_scales as _scales


class DoublePoleSim(PlantRole):
    """Trials from one initial condition until success or the trial limit."""

    def __init__(self, cfg):
        self.D = pack_plant(cfg)
        self.plant = plant_params(self.D)
        sim = cfg["double_pole_sim"]
        self.seed, self.run = sim["seed"], sim["run"]
        self.init = (self.D[dp.INIT_X], self.D[dp.INIT_TH1], self.D[dp.INIT_TH2])
        self.max_steps, self.max_trials = int(self.D[dp.MAX_STEPS]), int(self.D[dp.MAX_TRIALS])
        self.begin_run()

    def _start_trial(self):
        self.begin_trial()
        self.state = initial_state(self.D, self.init, self.seed, self.run, self.trial)

    def observation(self):
        raw, sc = np.empty(N_STATE), np.empty(N_STATE)
        x0 = observe(self.state, self.D, raw, sc)
        return Observation(raw, sc, np.array([x0]), self.reward, self.first, self.terminal, self.last, False,
                           self.obs_trial, self.total)

    def force(self, o_com):
        return self.D[dp.GAIN] * o_com

    def advance(self, F):
        self.state, R, fail, fin = step(self.state, F, self.plant)
        return R, fail, fin


def input_scales(cfg, raw):
    """The divisors of a learner's inputs: 1 for raw states, else the scaling ranges."""
    out = np.empty(N_STATE)
    _scales(pack_plant(cfg), raw, out)
    return out
