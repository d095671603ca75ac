"""The per-step messages: the labelled observation (sensor_msgs/JointState, one name per number),
the learners' outputs and the command, and the JSON summaries."""
import json
from array import array

import numpy as np
from sensor_msgs.msg import JointState
from std_msgs.msg import String

from ..tasks.common import Observation

OBS_SCALARS = ("reward", "first", "terminal", "last", "check", "trial", "step")


def labelled(stamp, names, values):
    m = JointState()
    m.header.stamp = stamp
    m.name = list(names)
    m.position = array("d", [float(v) for v in values])
    return m


def stamp_key(stamp):
    return stamp.sec * 1_000_000_000 + stamp.nanosec


def observation_names(n_inputs, n_reflexes):
    return ([f"x_{k + 1}" for k in range(n_inputs)] + [f"z_{k + 1}" for k in range(n_inputs)]
            + [f"reflex_{r + 1}" for r in range(n_reflexes)] + list(OBS_SCALARS))


_LAYOUTS = {}


def parse_observation(msg, n_inputs):
    """An Observation from the labelled JointState, or ValueError naming what is wrong."""
    names = msg.name
    if len(names) != len(msg.position):
        raise ValueError(f"{len(names)} names but {len(msg.position)} values")
    n_ref = len(names) - 2 * n_inputs - len(OBS_SCALARS)
    layout = _LAYOUTS.get((n_inputs, n_ref))
    if layout is None and n_ref >= 1:
        layout = _LAYOUTS.setdefault((n_inputs, n_ref), observation_names(n_inputs, n_ref))
    if layout is None or names != layout:
        raise ValueError(f"expected the entries {', '.join(observation_names(n_inputs, max(1, n_ref)))}; "
                         f"got {len(names)} entries")
    p = np.asarray(msg.position, dtype=float)
    k = 2 * n_inputs + n_ref
    reward, first, terminal, last, check, trial, step = p[k:].tolist()
    return Observation(p[:n_inputs].copy(), p[n_inputs:2 * n_inputs].copy(), p[2 * n_inputs:k].copy(), reward,
                       bool(first), bool(terminal), bool(last), bool(check), int(trial), int(step))


def observation_msg(stamp, obs):
    n, r = len(obs.raw), len(obs.reflex)
    names = _LAYOUTS.get((n, r)) or _LAYOUTS.setdefault((n, r), observation_names(n, r))
    m = JointState()
    m.header.stamp = stamp
    m.name = names
    m.position = array("d", np.concatenate([obs.raw, obs.scaled, obs.reflex, [
        obs.reward, obs.first, obs.terminal, obs.last, obs.check, obs.trial, obs.step]]).tobytes())
    return m


def json_msg(obj):
    return String(data=json.dumps(obj, sort_keys=True))


def load_npz(path):
    with np.load(path) as z:
        return {k: z[k] for k in z.files}
