"""The graph's roles one step at a time, without ROS: the simulator, the two learners and the
mixer as small objects that call the same compiled core functions as the batch engine's kernel,
in the same order. The nodes wrap these; the equivalence with the engine is tested here and over
the graph."""
import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from .core.cartpole import failed, reflex, rk4
from .core.ico import ico_output
from .core.learners import ac_act, ac_begin, ac_learn, decay_scale, ico_learn
from .core.mixer import mix
from .core.noise import STREAM_EXPLORATION, stream_key
from .core.td import TIMING_PROGRAM
from .engine import pack as L
from .engine.kernel import ac_params, initial_velocities, observe
from .engine.pack import pack


@dataclass
class Observation:
    """What the simulator publishes each step (the fields a learner needs)."""
    raw: np.ndarray          # x_k in SI units
    scaled: np.ndarray       # x_k mapped onto [-1, 1]
    reflex: np.ndarray       # x0 per reflex
    reward: float
    first: bool              # first step of a trial: no transition to learn from
    terminal: bool           # failure: TD error without bootstrap
    last: bool               # the trial ends here: no command is needed
    check: bool              # the two-trial rule's check trial: exploration and ICO learning off
    trial: int
    step: int                # steps taken so far in the run (the noise counter)


class CartPoleSim:
    """Trials from one initial condition until success or the trial limit (Sec. 5.1)."""

    def __init__(self, cfg):
        self.pk = pack(cfg)
        self.P = self.pk.P
        self.seed = cfg["cartpole_sim"]["seed"]
        self.run = cfg["cartpole_sim"]["run"]
        self.max_steps = int(self.P[L.MAX_STEPS])
        self.max_trials = int(self.P[L.MAX_TRIALS])
        self.two_trial = self.P[L.TWO_TRIAL] != 0.0
        self.for_good = int(self.P[L.TWO_TRIAL]) == L.RULE_SECOND_SUCCESS
        self.total = 0
        self.trial = 0
        self.checking = False
        self.done = False
        self.status = None
        self.trial_log = []
        self._start_trial()

    def _start_trial(self):
        xd, thd = initial_velocities(self.P, self.seed, self.run, self.trial)
        self.obs_trial = self.trial  # the trial's index on all its observations, the last included
        self.state = (self.P[L.INIT_X], xd, self.P[L.INIT_TH], thd)
        self.steps = 0
        self.reward = 0.0
        self.first = True
        self.terminal = False
        self.last = False

    def observation(self):
        raw, sc = np.empty(4), np.empty(4)
        x, xd, th, thd = self.state
        observe(x, xd, th, thd, self.P, raw, sc)
        x0 = np.array([reflex(x, th, self.P[L.REF_X], self.P[L.REF_TH])])
        return Observation(raw, sc, x0, self.reward, self.first, self.terminal, self.last, self.checking,
                           self.obs_trial, self.total)

    def force(self, o_com):
        return self.P[L.GAIN] * o_com

    def step(self, o_com):
        """Apply the command; returns the trial summary when the trial ended, else None.
        A non-finite command is refused: the trial ends as failed, the state is not integrated."""
        if self.done or self.last:
            raise RuntimeError("the trial has ended; call next_trial()")
        P = self.P
        F = self.force(o_com)
        self.first = False
        if not math.isfinite(F):
            self.terminal = self.last = True
            self.reward = -1.0
            return self._end(False, "invalid command")
        self.state = rk4(*self.state, F, P[L.DT], P[L.G], P[L.M], P[L.MP], P[L.L], P[L.MU_C], P[L.MU_P])
        self.total += 1
        self.steps += 1
        x, _, th, _ = self.state
        fail = failed(x, th, P[L.X_LIM], P[L.TH_LIM])
        self.reward = -1.0 if fail else 0.0
        self.terminal = bool(fail)
        if not all(math.isfinite(s) for s in self.state):
            self.terminal = self.last = True
            return self._end(False, "diverged")
        if fail:
            self.last = True
            return self._end(False, "failure")
        if self.steps >= self.max_steps:
            self.last = True
            return self._end(True, "balanced")
        return None

    def _end(self, ok, reason):
        summary = {"trial": self.trial, "steps": self.steps, "success": ok, "reason": reason,
                   "check_trial": self.checking, "total_steps": self.total}
        self.trial_log.append(summary)
        self.trial += 1
        if reason == "diverged":
            self.done, self.status = True, "diverged"
        elif ok and not (self.two_trial and not self.checking):
            self.done, self.status = True, "success"
        elif self.trial >= self.max_trials:
            self.done, self.status = True, "trial_limit"
        self.checking = (ok and self.two_trial and not self.checking) or (self.checking and self.for_good)
        return summary

    def next_trial(self):
        if not self.done:
            self._start_trial()

    def run_summary(self):
        return {"status": self.status, "trials": self.trial, "total_steps": self.total}


class IcoLearner:
    """O_ICO (Eq. 1) and the rho update (Eq. 2) from successive observations."""

    def __init__(self, cfg, rho=None):
        self.pk = pack(cfg, cartpole=False)
        P = self.P = self.pk.P
        n = cfg["ico_learner"]["n_inputs"]
        self.use_raw = P[L.ICO_RAW] != 0.0
        self.mu, self.rule, self.thresh = P[L.MU], int(P[L.RULE]), P[L.THRESH]
        self.start = P[L.ICO_START]
        self.rho = np.zeros(n) if rho is None else np.array(rho, dtype=float)
        if self.rho.shape != (n,):
            raise ValueError(f"ico_learner: {self.rho.size} saved weights for n_inputs = {n}")
        self.prev = None

    def retune(self, cfg):
        """Live parameters (config.LIVE) from the next step on."""
        self.P[:] = pack(cfg, cartpole=False).P
        self.mu, self.thresh = self.P[L.MU], self.P[L.THRESH]

    def active(self, obs):
        return obs.trial >= self.start

    def on_observation(self, obs):
        """Returns O_ICO(t), or None for the last observation of a trial."""
        z = obs.raw if self.use_raw else obs.scaled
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

    def __init__(self, cfg, w=None, v=None, s=0.0, arrivals=0):
        pk = self.pk = pack(cfg, cartpole=False)
        n = cfg["actor_critic"]["n_inputs"]
        if len(cfg["actor_critic"]["critic_counts"]) != n:
            raise ValueError(f"actor_critic.critic_counts: the critic's grid needs one dimension per input "
                             f"({n}), got {len(cfg['actor_critic']['critic_counts'])}")
        P = self.P = pk.P
        self.key = np.uint64(stream_key(cfg["actor_critic"]["seed"], cfg["actor_critic"]["run"], STREAM_EXPLORATION))
        self.actor_raw, self.critic_raw = P[L.ACTOR_RAW] != 0.0, P[L.CRITIC_RAW] != 0.0
        self.start = P[L.AC_START]
        Mb = pk.M
        self.w = np.zeros(n) if w is None else np.array(w, dtype=float)
        self.v = np.zeros(Mb) if v is None else np.array(v, dtype=float)
        if self.w.shape != (n,) or self.v.shape != (Mb,):
            raise ValueError(f"actor_critic: saved weights do not fit {n} inputs and {Mb} critic bases")
        self.S = np.zeros(9)
        self.S[S_SIG] = float(s)
        self.S[S_ARR] = float(arrivals)
        self.ua_prev = np.zeros(n)
        self.e_old = np.empty(pk.centres.shape[0])
        self.e_new = np.empty(pk.centres.shape[0])
        self.y_old = np.empty(3 * Mb + 1)
        self.y_new = np.empty(3 * Mb + 1)

    def on_observation(self, obs):
        """Returns O_RL(t), or None for the last observation of a trial."""
        if (obs.first or not self.S[S_PREV]) and obs.trial < self.start:
            self.S[S_PREV] = 0.0
            return 0.0
        pk = self.pk
        uc = obs.raw if self.critic_raw else obs.scaled
        ua = obs.raw if self.actor_raw else obs.scaled
        # One compiled call per observation: a numba call from Python costs per argument.
        o = ac_observation_step(self.P, pk.centres, pk.inv_widths, pk.offsets, pk.counts, self.key, self.v, self.w,
                                self.e_old, self.e_new, self.y_old, self.y_new, self.S, uc, ua, self.ua_prev,
                                obs.first, obs.last, obs.terminal, obs.reward, obs.check, obs.step)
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


S_V, S_INVZ, S_SIG, S_FILT, S_EPS, S_N, S_SIGMA, S_PREV, S_ARR = range(9)


@njit(cache=True)
def ac_observation_step(P, centres, inv_widths, offsets, counts, key, v, w, e_old, e_new, y_old, y_new, S,
                        uc, ua, ua_prev, first, last, terminal, reward, check, step):
    """ActorCritic.on_observation's arithmetic: the kernel's calls, in the kernel's order."""
    hp = ac_params(P)
    if first or S[S_PREV] == 0.0:
        S[S_INVZ], S[S_V] = ac_begin(v, uc, centres, inv_widths, offsets, counts, P[L.PRUNE], e_old, y_old,
                                     hp.timing)
        S[S_FILT] = 0.0
    else:
        ua_learn = ua if hp.timing == TIMING_PROGRAM else ua_prev
        learn = (not check) or P[L.LEARN_CHECK] != 0.0
        _, S[S_V], S[S_SIG], S[S_INVZ] = ac_learn(
            v, w, e_old, S[S_INVZ], e_new, y_old, y_new, uc, centres, inv_widths, offsets, counts, P[L.PRUNE],
            ua_learn, reward, terminal, S[S_V], S[S_EPS], S[S_SIGMA], S[S_SIG], learn, hp)
    S[S_PREV] = 0.0
    if last:
        if terminal and reward > 0.0 and not check:
            S[S_ARR] += 1.0
        return 0.0
    o_rl, S[S_EPS], S[S_N], S[S_FILT], S[S_SIGMA] = ac_act(
        key, step, S[S_V], w, ua, S[S_FILT], S[S_SIG], P[L.XI], P[L.VMAX], P[L.VMIN], int(P[L.EXPL]),
        P[L.BETA], 0.0 if check else decay_scale(S[S_ARR], P[L.DECAY]), P[L.EXPL_CAP], P[L.ELIG_DRAW] != 0.0)
    for k in range(ua.shape[0]):
        ua_prev[k] = ua[k]
    S[S_PREV] = 1.0
    return o_rl


class Mixer:
    """O_COM = zeta (O_ICO + O_RL) (Eq. 10)."""

    def __init__(self, cfg):
        self.P = pack(cfg, cartpole=False).P

    def retune(self, cfg):
        self.P[:] = pack(cfg, cartpole=False).P

    def combine(self, o_ico, o_rl, ico_active, rl_active):
        return mix(o_ico, o_rl, ico_active, rl_active, self.P[L.ZETA], self.P[L.ZETA_ALONE] != 0.0)


def run_in_process(cfg):
    """One learning run through the four roles in turn, as the lockstep graph performs it.
    Returns the simulator's per-trial log, the final weights (rho, w) and the run summary."""
    sim, ico, ac, mx = make_sim(cfg), IcoLearner(cfg), ActorCritic(cfg), Mixer(cfg)
    use_ico, use_rl = cfg["mixer"]["use_ico"], cfg["mixer"]["use_rl"]
    weights = []
    while True:
        obs = sim.observation()
        o_i = ico.on_observation(obs) if use_ico else 0.0
        o_r = ac.on_observation(obs) if use_rl else 0.0
        if obs.last:
            # The learners have learned from the trial's last step: the trial's weights.
            weights.append(np.concatenate([ico.rho, ac.w]))
            if sim.done:
                break
            sim.next_trial()
            continue
        ico_on = use_ico and obs.trial >= ico.start
        rl_on = use_rl and obs.trial >= ac.start
        sim.step(mx.combine(o_i, o_r, ico_on, rl_on))
    return sim.trial_log, np.array(weights), sim.run_summary()


class RobotSim:
    """The mobile robot of Sec. 5.2 in pymunk: a kinematic disc driven by the differential drive,
    the arena's walls as static segments (contact by pymunk's shape query), the IR sensors as
    pymunk ray queries. The pose is integrated by pymunk; the sensors and rules are the core's, so
    a run equals the batch engine's (test/test_robot.py)."""

    WALLS = 1  # collision category of the walls

    def __init__(self, cfg):
        import pymunk
        from .core import robot as R
        from .engine.pack import pack_world
        self.R = R
        self.cfg = cfg
        c = cfg["robot_sim"]
        self.pk = pack(cfg, cartpole=False)
        self.P = self.pk.P
        self.W, self.checks = pack_world(cfg)
        self.seed, self.run = c["seed"], c["run"]
        self.dt = c["dt"]
        self.ir_range = c["ir_range"]
        self.max_steps = int(self.W[L.W_MAX_STEPS])
        self.max_trials = c["max_trials"]
        self.check_after = c["check_after"]
        self.stop = c["stop_on_success"]
        self.space = pymunk.Space()
        half = 0.5 * c["arena_size"]
        corners = [(-half, -half), (half, -half), (half, half), (-half, half)]
        self.walls = [pymunk.Segment(self.space.static_body, corners[i], corners[(i + 1) % 4], 0.0) for i in range(4)]
        for seg in self.walls:
            seg.filter = pymunk.ShapeFilter(categories=self.WALLS)
        self.body = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
        self.shape = pymunk.Circle(self.body, c["robot_radius"])
        self.shape.filter = pymunk.ShapeFilter(categories=2, mask=self.WALLS)
        self.space.add(self.body, self.shape, *self.walls)
        self.ray_filter = pymunk.ShapeFilter(mask=self.WALLS)
        self.total = 0
        self.trial = 0       # learning and check trials
        self.learning = 0    # learning trials
        self.queue = []      # check headings still to run
        self.checking = False
        self.first_pass = 0
        self.done = False
        self.status = None
        self.trial_log = []
        self.u = 0.0
        self._start_trial()

    def _start_trial(self):
        from .engine.robot_kernel import start_heading
        self.checking = bool(self.queue)
        heading = (self.W[L.W_HEAD] + self.queue[0] if self.checking
                   else start_heading(self.W, self.seed, self.run, self.learning))
        self.body.position = (self.W[L.W_SX], self.W[L.W_SY])
        self.body.angle = heading
        self.body.velocity = (0.0, 0.0)
        self.body.angular_velocity = 0.0
        self.space.reindex_shapes_for_body(self.body)
        self.heading0 = heading
        self.obs_trial = self.trial
        self.steps = 0
        self.reward = 0.0
        self.first = True
        self.terminal = False
        self.last = False
        self._sense()

    def _sense(self):
        self.raw, self.scaled, self.x0 = np.empty(2), np.empty(2), np.zeros(2)
        from .engine.robot_kernel import sense
        x, y = self.body.position
        self.D = sense(x, y, self.body.angle, self.W, self.raw, self.scaled, self.x0)

    @property
    def pose(self):
        x, y = self.body.position
        return x, y, self.body.angle

    def observation(self):
        return Observation(self.raw.copy(), self.scaled.copy(), self.x0.copy(), self.reward, self.first,
                           self.terminal, self.last, self.checking, self.obs_trial, self.total)

    def velocity(self, u):
        """(forward speed, yaw rate) for the command u."""
        W = self.W
        return self.R.drive(u, W[L.W_SPEED], W[L.W_BASE], W[L.W_UCLIP])

    def touching_wall(self):
        return bool(self.space.shape_query(self.shape))

    def ir(self):
        """8 IR readings, front first and then clockwise every 45 deg: -1 sees nothing within
        ir_range of the body, +1 touches a wall; and the distances beyond the body [m] (inf: none)."""
        x, y, a = self.pose
        r = self.shape.radius
        reach = r + self.ir_range
        readings, dists = np.full(8, -1.0), np.full(8, math.inf)
        for k in range(8):
            b = a - k * math.pi / 4
            q = self.space.segment_query_first((x, y), (x + reach * math.cos(b), y + reach * math.sin(b)), 0.0,
                                               self.ray_filter)
            if q is not None:
                d = max(0.0, q.alpha * reach - r)
                dists[k] = d
                readings[k] = min(1.0, max(-1.0, 1.0 - 2.0 * d / self.ir_range))
        return readings, dists

    def step(self, u):
        """Apply the steering command; returns the trial summary when the trial ended, else None."""
        if self.done or self.last:
            raise RuntimeError("the trial has ended; call next_trial()")
        R, W = self.R, self.W
        self.first = False
        self.u = u
        if not math.isfinite(u):
            self.terminal = self.last = True
            self.reward = 0.0
            return self._end(R.END_INVALID)
        v, om = self.velocity(u)
        a = self.body.angle
        self.body.velocity = (v * math.cos(a), v * math.sin(a))
        self.body.angular_velocity = om
        self.space.step(self.dt)
        self.total += 1
        self.steps += 1
        dg_prev, db_prev = self.D
        self._sense()
        dg, db = self.D
        end = R.trial_end(dg, db, self.touching_wall(), self.steps, self.max_steps, W[L.W_RESET_D])
        self.reward = R.reward_step(dg, db, dg_prev, db_prev, W[L.W_REWARD_D], int(W[L.W_REWARD_MODE]))
        self.terminal = end in (R.END_GOAL, R.END_BLUE, R.END_WALL)
        if end == R.END_NONE:
            return None
        self.last = True
        return self._end(end)

    def _end(self, end):
        R = self.R
        summary = {"trial": self.trial, "learning_trial": self.learning, "check_trial": self.checking,
                   "steps": self.steps, "end": R.END_NAMES[end], "success": end == R.END_GOAL,
                   "heading_deg": math.degrees(self.heading0), "total_steps": self.total}
        self.trial += 1
        if self.checking:
            self.queue = self.queue[1:] if end == R.END_GOAL else []
            if end == R.END_GOAL and not self.queue:
                self.first_pass = self.learning
                summary["success_test_passed"] = True
        else:
            self.learning += 1
            if self.first_pass == 0 and end != R.END_INVALID and (
                    self.check_after == "every" or (self.check_after == "goal" and end == R.END_GOAL)):
                self.queue = list(self.checks)
        self.trial_log.append(summary)
        if self.first_pass and self.stop:
            self.done, self.status = True, "success"
        elif not self.queue and self.learning >= self.max_trials:
            self.done, self.status = True, "success" if self.first_pass else "trial_limit"
        return summary

    def next_trial(self):
        if not self.done:
            self._start_trial()

    def run_summary(self):
        return {"status": self.status, "trials": self.learning, "success_trial": self.first_pass,
                "all_trials": self.trial, "total_steps": self.total}


def make_sim(cfg):
    """The task's simulator."""
    return RobotSim(cfg) if cfg["mixer"]["task"] == "robot" else CartPoleSim(cfg)
