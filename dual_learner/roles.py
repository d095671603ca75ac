"""The graph's roles one step at a time, without ROS: the two learners and the mixer as small
objects that call the same compiled core functions as the batch engine's kernels, in the same
order; each task's simulator role is in its folder, found through the task registry (tasks/__init__.py).
The nodes wrap these; the equivalence with the engine is tested here and over the graph."""
import numpy as np
from numba import njit

from . import params as L
from . import tasks
from .core.critic import Extras, scratch_size
from .core.ico import BEFORE_STEP, ico_output
from .core.learners import ac_act, ac_begin, ac_learn, decay_scale, ico_learn, ico_learn_seen
from .core.mixer import ADAPTIVE, COMBINATIONS, SEQUENTIAL, adapt_signal, adapt_zeta, combine, ico_to_actor, zeta_total
from .core.noise import STREAM_EXPLORATION, stream_key
from .core.td import TIMING_PROGRAM
from .params import ac_params, explore_params, mixer_params, pack
from .tasks.common import Observation  # noqa: F401  (the roles' message; tasks and nodes import it from there)


class IcoLearner:
    """O_ICO (Eq. 1) and the rho update (Eq. 2) from successive observations."""

    def __init__(self, cfg, rho=None):
        self.pk = pack(cfg, cartpole=False)
        P = self.P = self.pk.P
        n = cfg["ico_learner"]["n_inputs"]
        self.use_raw = P[L.ICO_RAW] != 0.0
        self.mu, self.rule, self.thresh = P[L.MU], int(P[L.RULE]), P[L.THRESH]
        self.start = P[L.ICO_START]
        self.handover = Handover(cfg)
        self.rho = np.zeros(n) if rho is None else np.array(rho, dtype=float)
        if self.rho.shape != (n,):
            raise ValueError(f"ico_learner: {self.rho.size} saved weights for n_inputs = {n}")
        self.prev = None
        self.before = int(P[L.ICO_TIMING]) == BEFORE_STEP
        self.seen = np.zeros(len(cfg["ico_learner"]["rho0"]))  # the reflex seen last (before_step)

    def retune(self, cfg):
        """Live parameters (config.LIVE) from the next step on."""
        self.P[:] = pack(cfg, cartpole=False).P
        self.mu, self.thresh = self.P[L.MU], self.P[L.THRESH]

    def active(self, obs):
        return obs.trial >= self.start and not self.handover.done

    def on_observation(self, obs):
        """Returns O_ICO(t), or None for the last observation of a trial."""
        self.handover.see(obs)
        z = obs.raw if self.use_raw else obs.scaled
        if self.before:
            # The authors' program: Eq. 2 at each state before its step, after O_ICO; a trial's last
            # state is not seen.
            if obs.last:
                return None
            act = self.active(obs)
            o = ico_output(self.pk.rho0, obs.reflex, self.rho, z) if act else 0.0
            ico_learn_seen(self.rho, z, self.seen, obs.reflex, self.pk.mask, self.mu, self.rule, self.thresh,
                           act and not obs.check)
            return o
        if not obs.first and self.prev is not None:
            z_prev, x0_prev, check, act = self.prev
            if act and not check:
                ico_learn(self.rho, z_prev, x0_prev, obs.reflex, self.pk.mask, self.mu, self.rule, self.thresh)
        self.prev = None
        if obs.last:
            return None
        act = self.active(obs)
        self.prev = (z.copy(), obs.reflex.copy(), obs.check, act)
        return ico_output(self.pk.rho0, obs.reflex, self.rho, z) if act else 0.0


class ActorCritic:
    """O_RL (Eq. 3-4) and the actor and critic updates (Eq. 5-9) from successive observations."""

    def __init__(self, cfg, w=None, v=None, s=0.0, arrivals=0, added=None):
        pk = self.pk = pack(cfg, cartpole=False)
        n = cfg["actor_critic"]["n_inputs"]
        if len(cfg["actor_critic"]["critic_counts"]) != n:
            raise ValueError(f"actor_critic.critic_counts: the critic's grid needs one dimension per input "
                             f"({n}), got {len(cfg['actor_critic']['critic_counts'])}")
        P = self.P = pk.P
        self.key = np.uint64(stream_key(cfg["actor_critic"]["seed"], cfg["actor_critic"]["run"], STREAM_EXPLORATION))
        self.actor_raw, self.critic_raw = P[L.ACTOR_RAW] != 0.0, P[L.CRITIC_RAW] != 0.0
        self.start = P[L.AC_START]
        self.handover = Handover(cfg)
        Mb = pk.M
        # The bases the critic adds while learning (add_bases): room for K beyond the grid's M,
        # as the kernel has (tasks.cartpole.kernel.run_one); added: the centres added so far.
        K = max(0, cfg["actor_critic"]["max_bases"] - Mb) if cfg["actor_critic"]["add_bases"] else 0
        D = len(pk.counts)
        inv_w = np.array([pk.inv_widths[pk.offsets[d]] / P[L.ADD_WIDTH] for d in range(D)])
        self.ext = Extras(np.zeros((K, D)), inv_w, np.zeros(1, np.int64), np.zeros(1), P[L.ADD_ACT], P[L.ADD_TD])
        if added is not None and len(added):
            added = np.asarray(added, dtype=float).reshape(-1, D)
            if len(added) > K:
                raise ValueError(f"actor_critic: {len(added)} saved added bases, room for {K}")
            self.ext.c[:len(added)] = added
            self.ext.n[0] = len(added)
        self.w = np.zeros(n) if w is None else np.array(w, dtype=float)
        self.v = np.zeros(Mb + K) if v is None else np.array(v, dtype=float)
        if self.w.shape != (n,) or self.v.shape != (Mb + K,):
            raise ValueError(f"actor_critic: saved weights do not fit {n} inputs and {Mb + K} critic bases")
        self.S = np.zeros(10)
        self.S[S_SIG] = float(s)
        self.S[S_ARR] = float(arrivals)
        self.ua_prev = np.zeros(n)
        self.e_old = np.empty(pk.centres.shape[0])
        self.e_new = np.empty(pk.centres.shape[0])
        self.y_old = np.empty(scratch_size(pk.counts, K))
        self.y_new = np.empty(scratch_size(pk.counts, K))

    @property
    def added(self):
        """The centres of the bases the critic added while learning (n x dimensions)."""
        return self.ext.c[:self.ext.n[0]].copy()

    def active(self, obs):
        return obs.trial >= self.start and self.handover.on_for_rl()

    def takes_over(self, obs):
        """Whether this observation is the sequential combination's switch: the actor then needs
        ICO's weights (`take_ico_weights`) before it acts."""
        return self.handover.due(obs)

    def take_ico_weights(self, rho):
        """The sequential combination's switch: w from ICO's rho (core.mixer.ico_to_actor)."""
        ico_to_actor(np.asarray(rho, dtype=float), self.handover.ico_scale, self.handover.actor_scale, self.w)

    @property
    def delta(self):
        """The TD error of the last transition learned from (0 if none)."""
        return self.S[S_DELTA]

    def on_observation(self, obs):
        """Returns O_RL(t), or None for the last observation of a trial."""
        self.handover.see(obs)
        self.S[S_DELTA] = 0.0
        if (obs.first or not self.S[S_PREV]) and not self.active(obs):
            self.S[S_PREV] = 0.0
            return 0.0
        pk = self.pk
        uc = obs.raw if self.critic_raw else obs.scaled
        ua = obs.raw if self.actor_raw else obs.scaled
        # One compiled call per observation: a numba call from Python costs per argument.
        o = ac_observation_step(self.P, pk.centres, pk.inv_widths, pk.offsets, pk.counts, self.key, self.v, self.w,
                                self.e_old, self.e_new, self.y_old, self.y_new, self.S, uc, ua, self.ua_prev,
                                obs.first, obs.last, obs.terminal, obs.reward, obs.check, obs.step, self.ext)
        return None if obs.last else o

    def retune(self, cfg):
        """Live parameters (config.LIVE) from the next step on: the compiled step reads P."""
        self.P[:] = pack(cfg, cartpole=False).P

    @property
    def s(self):
        return self.S[S_SIG]

    @property
    def arrivals(self):
        """Trials ended at a terminal step with positive reward (the robot's goal arrivals), which
        lower the exploration by exp(-arrivals / noise_decay)."""
        return int(self.S[S_ARR])


S_V, S_INVZ, S_SIG, S_FILT, S_EPS, S_N, S_SIGMA, S_PREV, S_ARR, S_DELTA = range(10)


@njit(cache=True)
def ac_observation_step(P, centres, inv_widths, offsets, counts, key, v, w, e_old, e_new, y_old, y_new, S,
                        uc, ua, ua_prev, first, last, terminal, reward, check, step, ext):
    """ActorCritic.on_observation's arithmetic: the kernel's calls, in the kernel's order."""
    hp = ac_params(P)
    if first or S[S_PREV] == 0.0:
        S[S_INVZ], S[S_V] = ac_begin(v, uc, centres, inv_widths, offsets, counts, P[L.PRUNE], e_old, y_old,
                                     hp.timing, ext)
        S[S_FILT] = 0.0
    else:
        ua_learn = ua if hp.timing == TIMING_PROGRAM else ua_prev
        learn = (not check) or P[L.LEARN_CHECK] != 0.0
        S[S_DELTA], S[S_V], S[S_SIG], S[S_INVZ] = ac_learn(
            v, w, e_old, S[S_INVZ], e_new, y_old, y_new, uc, centres, inv_widths, offsets, counts, P[L.PRUNE],
            ua_learn, reward, terminal, S[S_V], S[S_EPS], S[S_SIGMA], S[S_SIG], learn, True, hp, ext)
    S[S_PREV] = 0.0
    if last:
        if terminal and reward > 0.0 and not check:
            S[S_ARR] += 1.0
        return 0.0
    o_rl, S[S_EPS], S[S_N], S[S_FILT], S[S_SIGMA] = ac_act(
        key, step, S[S_V], w, ua, S[S_FILT], S[S_SIG], 0.0 if check else decay_scale(S[S_ARR], P[L.DECAY]),
        explore_params(P))
    for k in range(ua.shape[0]):
        ua_prev[k] = ua[k]
    S[S_PREV] = 1.0
    return o_rl


class Handover:
    """The sequential combination's switch as each learner sees it: at the first learning (not
    check) trial from switch_trial on, ICO stops and the actor-critic starts from ICO's weights,
    as the kernels do."""

    def __init__(self, cfg):
        self.sequential = COMBINATIONS[cfg["mixer"]["combination"]] == SEQUENTIAL
        self.switch = cfg["mixer"]["switch_trial"]
        self.done = False
        self.ico_scale = input_scales(cfg, cfg["ico_learner"]["inputs"] == "raw")
        self.actor_scale = input_scales(cfg, cfg["actor_critic"]["actor_inputs"] == "raw")

    def due(self, obs):
        return self.sequential and not self.done and obs.first and not obs.check and obs.trial >= self.switch

    def see(self, obs):
        if self.due(obs):
            self.done = True

    def on_for_rl(self):
        return self.done or not self.sequential


def input_scales(cfg, raw):
    """The divisors of a learner's inputs: the task kernel's own (1 for raw states; the cart-pole's
    input ranges; pi for the robot's bearings)."""
    return tasks.of(cfg).input_scales(cfg, raw)


class Mixer:
    """O_COM = zeta (O_ICO + O_RL) (Eq. 10), or the adaptive combination's zeta_ICO O_ICO +
    zeta_RL O_RL with the output weights learned after every step (core.mixer.adapt_zeta)."""

    def __init__(self, cfg):
        self.P = pack(cfg, cartpole=False).P
        self.adaptive = COMBINATIONS[cfg["mixer"]["combination"]] == ADAPTIVE
        self.zeta = np.full(2, self.P[L.ZETA])
        self.mx = mixer_params(self.P)  # (zeta, zeta_alone), made once: combine runs every step
        self.last = None  # (o_ico, o_rl) of a weighted step, for the update after it

    def retune(self, cfg):
        self.P[:] = pack(cfg, cartpole=False).P
        self.mx = mixer_params(self.P)

    def combine(self, o_ico, o_rl, ico_active, rl_active, check=False):
        weighted = bool(self.adaptive and ico_active and rl_active)
        self.last = (o_ico, o_rl) if weighted and not check else None
        return combine(o_ico, o_rl, ico_active, rl_active, self.mx, weighted, self.zeta)

    def adapt(self, obs, delta):
        """After a weighted step: the update from the observation it led to (R, x0) and the TD
        error of that transition."""
        if self.last is not None and not obs.first:
            c = adapt_signal(int(self.P[L.ADAPT_SIGNAL]), obs.reward, obs.reflex, delta)
            self.zeta[0], self.zeta[1] = adapt_zeta(self.zeta[0], self.zeta[1], self.last[0], self.last[1], c,
                                                    self.P[L.ADAPT_RATE], zeta_total(self.P[L.ZETA]))
        self.last = None


def run_in_process(cfg, roles=None):
    """One learning run through the four roles in turn, as the lockstep graph performs it.
    Returns the simulator's per-trial log, the final weights (rho, w) and the run summary; a
    dict `roles` receives the roles (sim, ico, ac, mixer)."""
    sim, ico, ac, mx = make_sim(cfg), IcoLearner(cfg), ActorCritic(cfg), Mixer(cfg)
    if roles is not None:
        roles.update(sim=sim, ico=ico, ac=ac, mixer=mx)
    use_ico, use_rl = cfg["mixer"]["use_ico"], cfg["mixer"]["use_rl"]
    weights = []
    while True:
        obs = sim.observation()
        if use_rl and ac.takes_over(obs):
            ac.take_ico_weights(ico.rho)
        o_i = ico.on_observation(obs) if use_ico else 0.0
        o_r = ac.on_observation(obs) if use_rl else 0.0
        mx.adapt(obs, ac.delta)
        if obs.last:
            # The learners have learned from the trial's last step: the trial's weights.
            weights.append(np.concatenate([ico.rho, ac.w, mx.zeta]))
            if sim.done:
                break
            sim.next_trial()
            continue
        ico_on = use_ico and ico.active(obs)
        rl_on = use_rl and ac.active(obs)
        sim.step(mx.combine(o_i, o_r, ico_on, rl_on, obs.check))
    return sim.trial_log, np.array(weights), sim.run_summary()


def make_sim(cfg):
    """The task's simulator role."""
    return tasks.of(cfg).make_sim(cfg)
