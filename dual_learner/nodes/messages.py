"""The per-step messages: the labelled observation (sensor_msgs/JointState, one name per number),
the learners' outputs and the command, and the JSON summaries.

The per-step JointStates go over the wire as their serialised bytes (`Layout`): built once for
their names, each step's stamp and numbers written into the bytes, and read back by offset. A
rclpy message object costs far more than the bytes: making and converting one (`JointState()`,
its properties' checks, and the C conversion at publish and at take) was most of a node's own
Python per step. The bytes are the standard CDR a rclpy publisher sends (padding zeroed), so
every tool reads them as the same JointState; what does not match the layout byte for byte (a
foreign publisher's padding, other names) is deserialised the ordinary way.

Each Layout and Template holds one buffer that every `encode` writes and then copies out: the nodes
run their callbacks on a single-threaded executor (nodes.runtime: the events or the single
executor), so no two callbacks write one buffer at once. A multi-threaded executor would need a
buffer per thread."""
import json
import struct
from array import array

import numpy as np
from builtin_interfaces.msg import Time
from rclpy.serialization import deserialize_message, serialize_message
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


def stamp_of(key):
    """The builtin_interfaces/Time of a stamp key (ns)."""
    sec, ns = divmod(key, 1_000_000_000)
    return Time(sec=sec, nanosec=ns)


_CDR_LE = b"\x00\x01\x00\x00"  # the encapsulation rmw_fastrtps writes: plain CDR, little endian
# A message that begins with a std_msgs/Header: the encapsulation, then the header's stamp (int32
# sec, uint32 nanosec), then its frame_id.
STAMP_AT = len(_CDR_LE)
STAMP_END = STAMP_AT + 8


class Layout:
    """A sensor_msgs/JointState with fixed names and positions only, as serialised bytes."""

    def __init__(self, names):
        self.names = list(names)
        b = bytearray(struct.pack("<iII", 0, 0, 1)) + b"\0"  # stamp, frame_id "" (length 1: its NUL)
        b += bytes(-len(b) % 4) + struct.pack("<I", len(self.names))
        for name in self.names:
            e = name.encode()
            b += bytes(-len(b) % 4) + struct.pack("<I", len(e) + 1) + e + b"\0"
        b += bytes(-len(b) % 4) + struct.pack("<I", len(self.names))
        b += bytes(-len(b) % 8)  # (CDR aligns to the payload's start, after the encapsulation)
        self.at = 4 + len(b)  # where the numbers start
        b += bytes(8 * len(self.names)) + struct.pack("<II", 0, 0)  # positions, no velocity, no effort
        self.buf = bytearray(_CDR_LE + b)
        self.size = len(self.buf)
        self.values = np.frombuffer(self.buf, dtype="<f8", count=len(self.names), offset=self.at)
        self.head = bytes(self.buf[STAMP_END:self.at])  # everything between the stamp and the numbers

    def encode(self, key, values):
        """The message's bytes, stamped `key` (ns), with `values` (one per name)."""
        self.values[:] = values
        return _stamped(self.buf, key)

    def decode(self, raw):
        """(stamp key, the numbers as a new array) of bytes in this layout, else None."""
        if len(raw) < self.size or raw[:STAMP_AT] != _CDR_LE or raw[STAMP_END:self.at] != self.head:
            return None
        sec, ns = struct.unpack_from("<iI", raw, STAMP_AT)
        return sec * 1_000_000_000 + ns, np.frombuffer(raw, dtype="<f8", count=len(self.names), offset=self.at).copy()


def _stamped(buf, key):
    """The bytes of a serialised message that begins with a std_msgs/Header, stamped `key` (ns)."""
    struct.pack_into("<iI", buf, STAMP_AT, *divmod(key, 1_000_000_000))
    return bytes(buf)


def _deserialized(raw):
    try:
        return deserialize_message(raw, JointState)
    except Exception as exc:  # rclpy raises its own error types for bad bytes
        raise ValueError(f"not a JointState: {exc}") from None


class Template:
    """A message of a fixed shape (its strings and its sequences' lengths never change; it begins
    with a std_msgs/Header) as serialised bytes, for the plant's state messages: serialised once
    from `msg`, with the offsets of the numbers that change found by writing sentinels into them.
    fields: (attribute path, None for a scalar or a sequence's length, numpy dtype "<f8" or "<f4");
    `encode` takes one value (or sequence) per field. `msg` itself is left as it is: the sentinels
    go into a copy. ValueError if it does not begin with a Header, or a field is not found."""

    def __init__(self, msg, fields):
        fields_of = msg.get_fields_and_field_types()
        if next(iter(fields_of.items()), None) != ("header", "std_msgs/Header"):
            raise ValueError(f"Template: {type(msg).__name__} does not begin with a std_msgs/Header "
                             f"(its fields: {', '.join(fields_of) or 'none'})")
        msg = deserialize_message(serialize_message(msg), type(msg))  # a copy to write sentinels into
        msg.header.stamp.sec, msg.header.stamp.nanosec = -123456789, 987654321
        if serialize_message(msg)[STAMP_AT:STAMP_END] != struct.pack("<iI", -123456789, 987654321):
            raise ValueError(f"Template: {type(msg).__name__}'s stamp is not at bytes {STAMP_AT}..{STAMP_END}")
        marks = []
        for i, (path, n, dtype) in enumerate(fields):
            base = 7777.0 if dtype == "<f4" else 987654.321  # exact in float32; unlikely in a message
            vals = [base + 32 * i + k for k in range(n or 1)]
            *outer, last = path.split(".")
            obj = msg
            for a in outer:
                obj = getattr(obj, a)
            setattr(obj, last, vals[0] if n is None else vals)
            marks.append((np.array(vals, dtype=dtype).tobytes(), n or 1, dtype))
        raw = serialize_message(msg)
        self.buf = bytearray(raw)
        self.views = []
        for mark, n, dtype in marks:
            at = raw.find(mark)
            if at < 0 or raw.find(mark, at + 1) >= 0:
                raise ValueError(f"Template: a field's place in the bytes is not found exactly once ({fields})")
            self.views.append(np.frombuffer(self.buf, dtype=dtype, count=n, offset=at))

    def encode(self, key, *values):
        for view, v in zip(self.views, values):
            view[:] = v
        return _stamped(self.buf, key)


_BY_NAMES = {}


def layout(names):
    """The one Layout of these names."""
    names = tuple(names)
    lay = _BY_NAMES.get(names)
    if lay is None:
        lay = _BY_NAMES[names] = Layout(names)
    return lay


COMMAND = ("o_com",)


def output_names(topic, adaptive):
    """The entries of a learner's output: its value and `active`; o_rl of the adaptive
    combination also `delta`, the TD error."""
    return (topic, "active", "delta") if adaptive and topic == "o_rl" else (topic, "active")


def read_labelled(raw, lay):
    """(stamp key, names, numbers) of a serialised JointState: by offset if it is in the layout
    `lay`, else deserialised (any names; ValueError if the bytes are no JointState, or names and
    positions differ in number)."""
    got = lay.decode(raw)
    if got is not None:
        return got[0], lay.names, got[1]
    msg = _deserialized(raw)
    if msg.name and len(msg.name) != len(msg.position):
        raise ValueError(f"{len(msg.name)} names but {len(msg.position)} values")
    return stamp_key(msg.header.stamp), list(msg.name), np.array(msg.position, dtype=float)


def observation_names(n_inputs, n_reflexes):
    return ([f"x_{k + 1}" for k in range(n_inputs)] + [f"z_{k + 1}" for k in range(n_inputs)]
            + [f"reflex_{r + 1}" for r in range(n_reflexes)] + list(OBS_SCALARS))


_OBS_LAYOUTS = {}


def observation_layout(n_inputs, n_reflexes):
    """The Layout of the observation (cached: the simulator asks each step)."""
    lay = _OBS_LAYOUTS.get((n_inputs, n_reflexes))
    if lay is None:
        lay = _OBS_LAYOUTS[n_inputs, n_reflexes] = layout(observation_names(n_inputs, n_reflexes))
    return lay


class ObservationReader:
    """The learners' and the mixer's reading of the serialised observation: by offset when it is
    in the layout of the last one read (every step of a graph), else deserialised and checked
    name by name (parse_observation)."""

    def __init__(self, n_inputs):
        self.n_inputs = n_inputs
        self.lay = None

    def read(self, raw):
        """(stamp key, Observation); ValueError naming what is wrong."""
        got = self.lay.decode(raw) if self.lay is not None else None
        if got is not None:
            return got[0], observation_from(got[1], self.n_inputs, self.n_ref)
        msg = _deserialized(raw)
        obs = parse_observation(msg, self.n_inputs)
        self.n_ref = len(obs.reflex)
        self.lay = observation_layout(self.n_inputs, self.n_ref)
        return stamp_key(msg.header.stamp), obs


def observation_from(p, n_inputs, n_ref):
    """An Observation of the numbers in the observation's order (views of p, which is the
    Observation's own)."""
    k = 2 * n_inputs + n_ref
    reward, first, terminal, last, check, trial, step = p[k:].tolist()
    return Observation(p[:n_inputs], p[n_inputs:2 * n_inputs], p[2 * n_inputs:k], reward, bool(first),
                       bool(terminal), bool(last), bool(check), int(trial), int(step))


def observation_values(obs, out):
    """The observation's numbers in its order, written into out."""
    n, r = len(obs.raw), len(obs.reflex)
    out[:n] = obs.raw
    out[n:2 * n] = obs.scaled
    out[2 * n:2 * n + r] = obs.reflex
    out[2 * n + r:] = (obs.reward, obs.first, obs.terminal, obs.last, obs.check, obs.trial, obs.step)
    return out


def observation_bytes(key, obs):
    """The serialised observation stamped `key` (ns)."""
    lay = observation_layout(len(obs.raw), len(obs.reflex))
    observation_values(obs, lay.values)
    return _stamped(lay.buf, key)


def parse_observation(msg, n_inputs):
    """An Observation from the labelled JointState, or ValueError naming what is wrong."""
    names = msg.name
    if len(names) != len(msg.position):
        raise ValueError(f"{len(names)} names but {len(msg.position)} values")
    n_ref = len(names) - 2 * n_inputs - len(OBS_SCALARS)
    if n_ref < 1 or names != observation_layout(n_inputs, n_ref).names:
        raise ValueError(f"expected the entries {', '.join(observation_names(n_inputs, max(1, n_ref)))}; "
                         f"got {len(names)} entries")
    return observation_from(np.array(msg.position, dtype=float), n_inputs, n_ref)


def observation_msg(stamp, obs):
    names = observation_layout(len(obs.raw), len(obs.reflex)).names
    m = JointState()
    m.header.stamp = stamp
    m.name = names
    m.position = array("d", observation_values(obs, np.empty(len(names))).tobytes())
    return m


def json_msg(obj):
    return String(data=json.dumps(obj, sort_keys=True))


def load_npz(path):
    with np.load(path) as z:
        return {k: z[k] for k in z.files}
