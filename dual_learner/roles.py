"""The graph's roles one step at a time, without ROS: the two learners and the mixer as small
objects that call the same compiled core functions as the batch engine's kernels, in the same
order; each task's simulator role is in its folder, found through the task registry (tasks/__init__.py).
The nodes wrap these; the equivalence with the engine is tested here and over the graph."""
from collections import namedtuple

import numpy as np
from numba import njit

from . import slots, tasks
from .core.critic import Extras, scratch_size
from .core.learners import AcBufs, AcMem, Critic, ac_act, ac_begin, ac_draw, ac_learn, decay_scale, ico_act, ico_learn, mixer_learn, mixer_out
from .core.mixer import ADAPTIVE, COMBINATIONS, SEQUENTIAL, ico_to_actor
from .core.noise import STREAM_EXPLORATION, stream_key
from .core.td import TIMING_PROGRAM
from .packing import ac_params, ico_params, mixer_params, pack
from .tasks.common import Observation  # noqa: F401  (the roles' message; tasks and nodes import it from there)


class IcoLearner:
    """O_ICO (Eq. 1) and the rho update (Eq. 2) from successive observations."""

    def __init__(self, cfg, rho=None):
        self.pk = pack(cfg)
        P = self.P = self.pk.P
        n = cfg["ico_learner"]["n_inputs"]
        self.use_raw = P[slots.ICO_RAW] != 0.0
        self.start = P[slots.ICO_START]
        self.handover = Handover(cfg)
        rho = np.zeros(n) if rho is None else np.array(rho, dtype=float)
        if rho.shape != (n,):
            raise ValueError(f"ico_learner: {rho.size} saved weights for n_inputs = {n}")
        n_r = len(cfg["ico_learner"]["rho0"])
        # The role's arrays, passed to its compiled step as one record: the previous state's inputs
        # and reflexes (after_step), the reflex seen last (before_step), whether the previous state
        # is one to learn from.
        self.r = IcoRole(P, self.pk.reflexes, rho, np.zeros(n), np.zeros(n_r), np.zeros(n_r), np.zeros(2))

    @property
    def rho(self):
        return self.r.rho

    @property
    def mu(self):
        """Eq. 2's rate as the next step uses it (P, retuned live)."""
        return self.P[slots.MU]

    @property
    def thresh(self):
        return self.P[slots.THRESH]

    def retune(self, cfg):
        """Live parameters (config.LIVE) from the next step on: the compiled step reads P."""
        self.P[:] = pack(cfg).P

    def active(self, obs):
        return obs.trial >= self.start and not self.handover.done

    def on_observation(self, obs):
        """Returns O_ICO(t), or None for the last observation of a trial."""
        self.handover.see(obs)
        z = obs.raw if self.use_raw else obs.scaled
        o = ico_observation_step(self.r, z, obs.reflex, obs.first, obs.last, self.active(obs), obs.check)
        return None if obs.last else o


IcoRole = namedtuple("IcoRole", "P refl rho z_prev x0_prev seen M")


@njit(cache=True)
def ico_observation_step(r, z, x0, first, last, act, check):
    """IcoLearner.on_observation's arithmetic: ICO's step over the transition that led here
    (core.learners.ico_learn, after_step), then at this state (ico_act), as the kernels call them."""
    ip = ico_params(r.P)
    M = r.M
    if not first and M[0] != 0.0:
        ico_learn(ip, r.refl, r.rho, r.z_prev, r.x0_prev, x0, M[1] != 0.0)
    M[0] = 0.0
    if last:  # a trial's last state: no output (before_step: not seen either)
        return 0.0
    o, _ = ico_act(ip, r.refl, r.rho, z, x0, r.seen, act, act and not check)
    z_prev, x0_prev = r.z_prev, r.x0_prev  # stored through names (a store through a field can be lost)
    for k in range(z.shape[0]):
        z_prev[k] = z[k]
    for k in range(x0.shape[0]):
        x0_prev[k] = x0[k]
    M[0] = 1.0
    M[1] = 1.0 if act and not check else 0.0
    return o


class ActorCritic:
    """O_RL (Eq. 3-4) and the actor and critic updates (Eq. 5-9) from successive observations."""

    def __init__(self, cfg, w=None, v=None, s=0.0, arrivals=0, added=None):
        pk = self.pk = pack(cfg)
        n = cfg["actor_critic"]["n_inputs"]
        if len(cfg["actor_critic"]["critic_counts"]) != n:
            raise ValueError(f"actor_critic.critic_counts: the critic's grid needs one dimension per input "
                             f"({n}), got {len(cfg['actor_critic']['critic_counts'])}")
        P = self.P = pk.P
        self.key = np.uint64(stream_key(cfg["actor_critic"]["seed"], cfg["actor_critic"]["run"], STREAM_EXPLORATION))
        self.actor_raw, self.critic_raw = P[slots.ACTOR_RAW] != 0.0, P[slots.CRITIC_RAW] != 0.0
        self.start = P[slots.AC_START]
        self.handover = Handover(cfg)
        Mb = pk.M
        # The bases the critic adds while learning (add_bases): room for K beyond the grid's M,
        # as the kernel has (tasks.cartpole.kernel.run_one); added: the centres added so far.
        K = max(0, cfg["actor_critic"]["max_bases"] - Mb) if cfg["actor_critic"]["add_bases"] else 0
        D = len(pk.counts)
        inv_w = np.array([pk.inv_widths[pk.offsets[d]] / P[slots.ADD_WIDTH] for d in range(D)])
        self.ext = Extras(np.zeros((K, D)), inv_w, np.zeros(1, np.int64), np.zeros(1), P[slots.ADD_ACT], P[slots.ADD_TD])
        if added is not None and len(added):
            added = np.asarray(added, dtype=float).reshape(-1, D)
            if len(added) > K:
                raise ValueError(f"actor_critic: {len(added)} saved added bases, room for {K}")
            self.ext.c[:len(added)] = added
            self.ext.n[0] = len(added)
        w = np.zeros(n) if w is None else np.array(w, dtype=float)
        v = np.zeros(Mb + K) if v is None else np.array(v, dtype=float)
        if w.shape != (n,) or v.shape != (Mb + K,):
            raise ValueError(f"actor_critic: saved weights do not fit {n} inputs and {Mb + K} critic bases")
        S = np.zeros(10)
        S[S_SIG] = float(s)
        S[S_ARR] = float(arrivals)
        n_e, n_f = pk.centres.shape[0], scratch_size(pk.counts, K)
        # The role's arrays, passed to its compiled step as one record.
        self.r = AcRole(P, pk.grid, Critic(v, pk.grid, self.ext), w, S, np.zeros(n), np.empty(n_e), np.empty(n_e),
                        np.empty(n_f), np.empty(n_f))

    @property
    def w(self):
        return self.r.w

    @property
    def v(self):
        return self.r.cr.v

    @property
    def S(self):
        """The step's values from one observation to the next (the S_* slots)."""
        return self.r.S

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
        uc = obs.raw if self.critic_raw else obs.scaled
        ua = obs.raw if self.actor_raw else obs.scaled
        # One compiled call per observation: a numba call from Python costs per argument.
        o = ac_observation_step(self.r, self.key, uc, ua, obs.first, obs.last, obs.terminal, obs.reward, obs.check,
                                obs.step)
        return None if obs.last else o

    def retune(self, cfg):
        """Live parameters (config.LIVE) from the next step on: the compiled step reads P."""
        self.P[:] = pack(cfg).P

    @property
    def s(self):
        return self.S[S_SIG]

    @property
    def arrivals(self):
        """Trials ended at a terminal step with positive reward (the robot's goal arrivals), which
        lower the exploration by exp(-arrivals / noise_decay)."""
        return int(self.S[S_ARR])


S_V, S_INVZ, S_SIG, S_FILT, S_EPS, S_N, S_SIGMA, S_PREV, S_ARR, S_DELTA = range(10)
AcRole = namedtuple("AcRole", "P grid cr w S ua_prev e_old e_new y_old y_new")


@njit(cache=True)
def ac_observation_step(r, key, uc, ua, first, last, terminal, reward, check, step):
    """ActorCritic.on_observation's arithmetic: the actor-critic's step over the transition that led
    here (core.learners.ac_learn; ac_begin at a trial's first state), then at this state (ac_act),
    as the kernels call them."""
    P, S = r.P, r.S
    hp = ac_params(P)
    mem = AcMem(S[S_V], S[S_INVZ], S[S_FILT], S[S_SIG], S[S_EPS], S[S_SIGMA], S[S_N])
    if first or S[S_PREV] == 0.0:
        mem = ac_begin(hp, r.cr, uc, r.e_old, r.y_old, mem)
    else:
        ua_learn = ua if hp.timing == TIMING_PROGRAM else r.ua_prev
        learn = (not check) or P[slots.LEARN_CHECK] != 0.0
        S[S_DELTA], mem = ac_learn(hp, r.cr, r.w, AcBufs(r.e_old, r.e_new, r.y_old, r.y_new, uc, ua_learn), mem,
                                   reward, terminal, learn, True)
    S[S_PREV] = 0.0
    o_rl = 0.0
    if not last:
        scale = 0.0 if check else decay_scale(S[S_ARR], P[slots.DECAY])
        o_rl, mem = ac_act(hp, r.w, ua, mem, ac_draw(hp, key, step), scale)
        ua_prev = r.ua_prev  # stored through a name (a store through a field can be lost)
        for k in range(ua.shape[0]):
            ua_prev[k] = ua[k]
        S[S_PREV] = 1.0
    elif terminal and reward > 0.0 and not check:
        S[S_ARR] += 1.0
    S[S_V], S[S_INVZ], S[S_FILT], S[S_SIG], S[S_EPS], S[S_SIGMA], S[S_N] = mem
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
        self.P = pack(cfg).P
        self.adaptive = COMBINATIONS[cfg["mixer"]["combination"]] == ADAPTIVE
        self.zeta = np.full(2, self.P[slots.ZETA])
        self.mp = mixer_params(self.P)  # made once: the mixer's step runs every step
        self.last = None  # (o_ico, o_rl) of a weighted step, for the update after it

    def retune(self, cfg):
        self.P[:] = pack(cfg).P
        self.mp = mixer_params(self.P)

    def combine(self, o_ico, o_rl, ico_active, rl_active, check=False):
        """The mixer's step at a state (core.learners.mixer_out)."""
        weighted = bool(self.adaptive and ico_active and rl_active)
        self.last = (o_ico, o_rl) if weighted and not check else None
        return mixer_out(self.mp, o_ico, o_rl, ico_active, rl_active, weighted, self.zeta)

    def adapt(self, obs, delta):
        """After a weighted step: the mixer's step over the transition (core.learners.mixer_learn),
        from the observation it led to (R, x0) and that transition's TD error."""
        if self.last is not None and not obs.first:
            mixer_learn(self.mp, self.zeta, self.last[0], self.last[1], obs.reward, obs.reflex, delta)
        self.last = None


def run_in_process(cfg, roles=None, budget=None):
    """One learning run through the four roles in turn, as the lockstep graph performs it.
    Returns the simulator's per-trial log, the final weights (rho, w) and the run summary; a
    dict `roles` receives the roles (sim, ico, ac, mixer). With `budget`, the run also stops once
    the plant has taken that many steps; a trial cut there is not in the log."""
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
        if budget is not None and sim.total >= budget:
            break
        ico_on = use_ico and ico.active(obs)
        rl_on = use_rl and ac.active(obs)
        sim.step(mx.combine(o_i, o_r, ico_on, rl_on, obs.check))
    return sim.trial_log, np.array(weights), sim.run_summary()


def make_sim(cfg):
    """The task's simulator role."""
    return tasks.of(cfg).make_sim(cfg)
