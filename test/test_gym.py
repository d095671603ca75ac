"""The paper's plants as Gymnasium environments (dual_learner.gym): Gymnasium's own checker, the
engine's draws and the engine's plant step, step for step."""
import math

import gymnasium  # noqa: E402  (in the test extra: a missing package fails, it does not skip)
import numpy as np
import pytest

from dual_learner import gym as dl_gym  # noqa: E402
from dual_learner import slots as S  # noqa: E402
from dual_learner.config import ConfigError  # noqa: E402

CARTPOLE_ID, ROBOT_ID = "dual_learner/CartPole-v0", "dual_learner/MobileRobot-v0"


def test_every_task_s_environment_is_registered():
    assert dl_gym.IDS == {"cartpole": CARTPOLE_ID, "robot": ROBOT_ID}
    assert all(i in gymnasium.registry for i in dl_gym.IDS.values())


@pytest.mark.parametrize("env_id", [CARTPOLE_ID, ROBOT_ID])
def test_gymnasium_s_checker_passes(env_id):
    from gymnasium.utils.env_checker import check_env
    env = gymnasium.make(env_id)
    check_env(env.unwrapped, skip_render_check=True)
    obs, _ = env.reset(seed=0)
    assert env.observation_space.contains(obs)


def test_a_cartpole_episode_from_a_chosen_start_is_the_engine_s_fixed_weight_rollout(paper_cfg):
    """Fig. 9's weights drive the environment from (2.1 m, 11 deg) at rest: every state, force and
    the failing step are bitwise those of the batch engine's rollout (tasks/cartpole/kernel.rollout)."""
    from dual_learner.core.actor import actor_output
    from dual_learner.core.ico import ico_output
    from dual_learner.core.mixer import mix
    from dual_learner.packing import pack
    from dual_learner.tasks.cartpole.experiments import FIG9_RHO, FIG9_W
    rho = np.array(FIG9_RHO)
    pk = pack(paper_cfg)
    env = gymnasium.make(CARTPOLE_ID, max_command=1e6)
    # Fig. 9's weights balance the pole for the whole run; rho alone (Fig. 10) fails within 0.2 s.
    for w_k, steps in ((np.array(FIG9_W), 3000), (np.zeros(4), 600)):
        ref = dl_gym_rollout(paper_cfg, pk, rho, w_k, steps)
        obs, info = env.reset(options={"start": (2.1, 0.0, 11.0, 0.0)})
        C = env.unwrapped.C
        for i in range(len(ref) - 1):
            assert np.array_equal(obs.view(np.uint64), ref[i, 1:5].view(np.uint64)), i
            z = obs if pk.P[S.ICO_RAW] != 0.0 else info["scaled"]
            ua = obs if pk.P[S.ACTOR_RAW] != 0.0 else info["scaled"]
            u = mix(ico_output(pk.rho0, info["reflex"], rho, z), actor_output(0.0, w_k, ua), True, True, pk.P[S.ZETA],
                    pk.P[S.ZETA_ALONE] != 0.0)
            assert C[S.C_GAIN] * u == ref[i, 5]
            obs, R, terminated, truncated, info = env.step(np.array([u]))
            assert not truncated and terminated == (i == len(ref) - 2 and len(ref) - 1 < steps)
            assert R == (-1.0 if terminated else 0.0)
        assert np.array_equal(obs.view(np.uint64), ref[-1, 1:5].view(np.uint64))
        assert (len(ref) - 1 == steps) == (w_k.any())


def dl_gym_rollout(cfg, pk, rho, w, steps):
    from dual_learner.tasks.cartpole.dynamics import pack_plant
    from dual_learner.tasks.cartpole.kernel import rollout
    trace = np.zeros((steps + 1, 6))
    n = rollout(pk.P, pack_plant(cfg), rho, w, pk.rho0, (2.1, math.radians(11.0)), steps, True, True, trace)
    return trace[:n + 1]


def test_reset_with_a_seed_draws_the_engine_s_run(paper_cfg):
    """reset(seed=r): run r of the file's seed, trial after trial, as the engine draws its initial
    velocities; a chosen (x, theta) keeps the draw."""
    from dual_learner.tasks.cartpole.dynamics import pack_plant
    from dual_learner.tasks.cartpole.kernel import initial_velocities
    C = pack_plant(paper_cfg.with_overrides({"cartpole_sim.init_noise_per_trial": True}))
    env = gymnasium.make(CARTPOLE_ID, overrides={"cartpole_sim.init_noise_per_trial": True})
    obs, _ = env.reset(seed=7)
    assert (obs[0], obs[2]) == (2.1, math.radians(11.0)) and (obs[1], obs[3]) == initial_velocities(C, 1, 7, 0)
    obs, _ = env.reset(options={"start": (1.0, -1.0)})
    assert (obs[0], obs[2]) == (1.0, math.radians(-1.0)) and (obs[1], obs[3]) == initial_velocities(C, 1, 7, 1)
    assert obs[1] != 0.0


def test_a_robot_episode_steps_as_the_engine_s_rollout():
    """The engine's fixed-weight robot trial (tasks/robot/kernel.rollout_robot): its commands,
    replayed in the environment, give its poses' bearings step for step and end where it ends."""
    from dual_learner import config
    from dual_learner.cli import presets_paths
    from dual_learner.packing import pack, pack_world
    from dual_learner.tasks.robot.kernel import T_COLS, T_PHI_B, T_PHI_G, T_U, rollout_robot
    cfg = config.load(presets_paths(["robot_eq5_draw"]))
    pk, (W, _) = pack(cfg), pack_world(cfg)
    trace = np.zeros((3000, T_COLS))
    heading_deg = math.degrees(W[S.W_HEAD]) + 20.0
    heading = math.radians(heading_deg)  # as the environment converts its option
    end, steps = rollout_robot(pk.P, W, pk.grid, pk.reflexes, np.array([1.0, -0.5]), np.array([0.5, -0.2]), heading,
                               True, True, trace)
    assert steps > 20
    env = gymnasium.make(ROBOT_ID)
    obs, _ = env.reset(options={"start": heading_deg})
    for i in range(steps):
        assert (obs[0], obs[1]) == (trace[i, T_PHI_G], trace[i, T_PHI_B]), i
        obs, R, terminated, truncated, info = env.step(np.array([trace[i, T_U]]))
        assert (terminated or truncated) == (i == steps - 1), i
    assert info["end"] == end


def test_bad_input_is_one_clear_error():
    with pytest.raises(ConfigError, match="not 'cartpole'"):
        gymnasium.make(CARTPOLE_ID, config="robot")
    env = gymnasium.make(CARTPOLE_ID)
    env.reset(seed=0)
    with pytest.raises(ValueError, match="not finite"):
        env.step(np.array([math.nan]))
