"""The graph's topics, held once: their types, QoS, who publishes and who reads them, and what they
carry. The nodes make their publishers and subscriptions from it (`publisher`, `subscription`), the
recorder records from it, and the topic tables of docs/INTERFACE.md are generated from it
(`dual-learner report docs/INTERFACE.md`; test_docs checks they are current)."""
import importlib
from dataclasses import dataclass

from rclpy.event_handler import PublisherEventCallbacks, SubscriptionEventCallbacks
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from . import executor_kind

# Per-step topics: reliable, so lockstep never loses a step; a few messages of depth cover the
# one or two in flight (re-sends included).
STEP_QOS = QoSProfile(reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST, depth=10)
# Trial summaries and weights (one message a trial): kept for late subscribers, up to the trial
# limit's order of magnitude, so a subscriber that joins late still gets the whole run.
LOG_QOS = QoSProfile(reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST, depth=1000,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)
# Run summary, the objects' poses: the last one stays available to late subscribers.
LATCHED_QOS = QoSProfile(reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST, depth=1,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL)
# /clock and cmd_vel as their usual publishers offer them (rclpy's default: reliable, keep last 10).
DEFAULT_QOS = QoSProfile(depth=10)

QOS = {"step": STEP_QOS, "log": LOG_QOS, "latched": LATCHED_QOS, "default": DEFAULT_QOS}
QOS_TEXT = {"default": "reliable, keep last 10"}

# The graphs a row belongs to: the cart-pole's, the robot's through robot_sim's step protocol, and
# the robot's on a base's standard topics (robot_sim interface: base, and base_bridge).
GRAPHS = ("cartpole", "robot", "base", "gym", "double_pole")


@dataclass(frozen=True)
class Topic:
    name: str            # relative to the task's namespace ("/clock": absolute)
    type: str            # the ROS type's name
    qos: str             # a key of QOS
    publisher: str
    subscribers: str
    content: str
    graph: str           # one of GRAPHS
    record: bool = True  # in the recorder's default topics
    when: str = ""       # "adaptive": only with /**.combination adaptive


_JS, _STR, _F64 = "sensor_msgs/msg/JointState", "std_msgs/msg/String", "std_msgs/msg/Float64MultiArray"


def _learner_rows(graph, sim, obs, summary, run, rho, w):
    return [
        Topic("observation", _JS, "step", sim, "ico_learner, actor_critic", obs, graph),
        Topic("o_ico", _JS, "step", "ico_learner", "mixer", "`o_ico`, `active`", graph),
        Topic("o_rl", _JS, "step", "actor_critic", "mixer", "`o_rl`, `active`", graph),
        Topic("trial_summary", _STR, "log", sim, "any", summary, graph),
        Topic("trial_stats", _F64, "log", sim, "any",
              "the trial's numbers for plotting tools: trial, steps, success, check_trial, total_steps (the labels in "
              "`layout.dim[0].label`)" if graph == "cartpole" else "as for the cart-pole", graph),
        Topic("run_summary", _STR, "latched", sim, "any", run, graph),
        Topic("ico_weights", _JS, "log", "ico_learner", "any", f"{rho} after each trial", graph),
        Topic("rl_weights", _JS, "log", "actor_critic", "any", f"{w} after each trial", graph),
        Topic("mixer_weights", _JS, "log", "mixer", "any",
              "`zeta_ico`, `zeta_rl` after each trial (combination adaptive only)", graph, when="adaptive"),
    ]


_OBS = ("labelled entries: `x_k` (raw inputs), `z_k` (scaled), `reflex_r`, `reward`, `first`, `terminal`, `last`, "
        "`check`, `trial`, `step`")
_ROBOT_OBS = ("as for the cart-pole, with `x_1`, `x_2` = φ_G, φ_B [rad], `z_k` = φ/π, `reflex_1`, `reflex_2` "
              "(green, blue)")
_ROBOT_SUMMARY = "JSON: trial, learning_trial, check_trial, steps, end (goal, blue, wall, time), heading_deg"
_ROBOT_RUN = "JSON: status, trials (learning), success_trial, all_trials, total_steps"

TOPICS = (
    [Topic("/clock", "rosgraph_msgs/msg/Clock", "default", "cartpole_sim", "every node", "sim time", "cartpole",
           record=False),
     Topic("joint_states", _JS, "step", "cartpole_sim", "tools",
           "joints `cart` (x, ẋ; effort: the force of the step that led here) and `pole` (θ, θ̇); every "
           "`state_every` steps while it has a subscriber", "cartpole"),
     Topic("command", _JS, "step", "mixer", "cartpole_sim", "`o_com` (F = force_gain · o_com)", "cartpole")]
    + _learner_rows("cartpole", "cartpole_sim", _OBS, "JSON: trial, steps, success, reason",
                    "JSON: status, trials, total_steps", "`rho_k`", "`w_k`")
    + [Topic("/clock", "rosgraph_msgs/msg/Clock", "default", "robot_sim", "every node", "sim time", "robot",
             record=False),
       Topic("odom", "nav_msgs/msg/Odometry", "step", "robot_sim", "tools",
             "pose in frame `odom` (x, y, yaw as a quaternion), twist in `base_link` (forward speed, yaw rate); "
             "every `state_every` steps while it has a subscriber", "robot"),
       Topic("ir", "sensor_msgs/msg/LaserScan", "step", "robot_sim", "tools",
             "the 8 IR rays from the front, clockwise every 45°: frame `base_link`, `ranges` from its origin = the "
             "body's radius + the distance beyond the body [m] (inf: nothing within `ir_range`), `intensities` = "
             "the reading on [−1, 1] (−1 nothing, +1 touching); sent with odom, while either has a subscriber", "robot"),
       Topic("sensing", _JS, "step", "robot_sim", "tools",
             "what the robot senses: joints `phi_G`, `phi_B` (the angles to the green goal and the blue object "
             "[rad]) and `D_G`, `D_B` (their distances [m]); sent with odom", "robot"),
       Topic("command", _JS, "step", "mixer", "robot_sim", "`o_com` (the steering u, positive = turn right)", "robot")]
    + _learner_rows("robot", "robot_sim", _ROBOT_OBS, _ROBOT_SUMMARY, _ROBOT_RUN, "`rho_1`, `rho_2`",
                    "`w_1`, `w_2`")
    + [Topic("/clock", "rosgraph_msgs/msg/Clock", "default", "the base (a simulator)", "every node", "sim time",
             "base", record=False),
       Topic("odom", "nav_msgs/msg/Odometry", "step", "the base", "base_bridge",
             "the base's pose in its odom frame and its twist", "base"),
       Topic("scan", "sensor_msgs/msg/LaserScan", "step", "the base", "base_bridge (wall_source scan)",
             "the laser's ranges (robot_sim: its 8 IR rays)", "base"),
       Topic("cmd_vel", "geometry_msgs/msg/Twist", "default", "base_bridge", "the base",
             "linear.x the forward speed, angular.z the yaw rate; TwistStamped instead with cmd_vel_type (the "
             "bridge's auto: the base's type)", "base"),
       Topic("goal_pose", "geometry_msgs/msg/PoseStamped", "latched", "any", "base_bridge",
             "moves the goal (green) in the odom frame", "base", record=False),
       Topic("avoid_pose", "geometry_msgs/msg/PoseStamped", "latched", "any", "base_bridge",
             "moves the object to avoid (blue) in the odom frame", "base", record=False),
       Topic("command", _JS, "step", "mixer", "base_bridge", "`o_com` (the steering u, positive = turn right)",
             "base")]
    + _learner_rows("base", "base_bridge", _ROBOT_OBS, _ROBOT_SUMMARY, _ROBOT_RUN, "`rho_1`, `rho_2`",
                    "`w_1`, `w_2`")
    + [Topic("/clock", "rosgraph_msgs/msg/Clock", "default", "gym_sim", "every node", "sim time", "gym", record=False),
       Topic("joint_states", _JS, "step", "gym_sim", "tools",
             "the environment's whole observation as joints `obs0` … (positions) and `action` (the action of the "
             "step that led here); every `state_every` steps while it has a subscriber", "gym"),
       Topic("command", _JS, "step", "mixer", "gym_sim", "`o_com` (the action: gym_sim.action_scale · o_com, "
             "clipped to a Box, or its sign for Discrete(2))", "gym")]
    + _learner_rows("gym", "gym_sim", "as for the cart-pole, `x_k` the observation's components gym_sim.inputs",
                    "JSON: trial, steps, success, reason", "JSON: status, trials, total_steps", "`rho_k`", "`w_k`")
    + [Topic("/clock", "rosgraph_msgs/msg/Clock", "default", "double_pole_sim", "every node", "sim time", "double_pole",
             record=False),
       Topic("joint_states", _JS, "step", "double_pole_sim", "tools",
             "joints `cart` (x, ẋ; effort: the force of the step that led here), `pole1` and `pole2` (θ1, θ̇1; θ2, "
             "θ̇2, from the upright); every `state_every` steps while it has a subscriber", "double_pole"),
       Topic("command", _JS, "step", "mixer", "double_pole_sim", "`o_com` (F = force_gain · o_com)", "double_pole")]
    + _learner_rows("double_pole", "double_pole_sim", "as for the cart-pole, `x_k` = x, ẋ, θ1, θ̇1, θ2, θ̇2",
                    "JSON: trial, steps, success, reason", "JSON: status, trials, total_steps", "`rho_k`", "`w_k`")
)

TYPES = {t.name: t.type for t in TOPICS}  # a name has one type in every graph (test_docs checks)


def _row(name, graph=None):
    for t in TOPICS:
        if t.name == name and graph in (None, t.graph):
            return t
    raise KeyError(f"{name} is not a topic of the graph (known: {', '.join(TYPES)})")


def qos_for(topic):
    """The QoS a subscriber of one of the graph's topics needs to match its publisher (a name
    with its namespace reads as the bare name)."""
    name = topic if topic == "/clock" else topic.rsplit("/", 1)[-1]
    try:
        return QOS[_row(name).qos]
    except KeyError:
        return STEP_QOS


def deep_qos(qos):
    """The same QoS with a deep history, for recording subscribers: a reader whose process is
    busy must not lose a step (a reader's depth may exceed the writer's)."""
    from copy import copy
    q = copy(qos)
    q.depth = max(q.depth, 1000)
    return q


def msg_class(type_name):
    pkg, kind, name = type_name.split("/")
    return getattr(importlib.import_module(f"{pkg}.{kind}"), name)


def _events(kind):
    """rclpy's default event handlers (a warning when an endpoint with incompatible QoS or type
    appears), except on the SingleThreadedExecutor: there each is a waitable that every wait
    adds to its wait set in Python, two for each of a node's dozen endpoints, which was most of
    the executor's time per step. The EventsExecutor runs them only when such an event comes."""
    if executor_kind() != "single":
        return None
    return kind(use_default_callbacks=False)


def publisher(node, name, topic=None, msg_type=None):
    """node's publisher of the table's topic `name` (on `topic`, a remapped name, if given; of
    msg_type instead of the table's type: cmd_vel as TwistStamped)."""
    t = _row(name)
    return node.create_publisher(msg_type or msg_class(t.type), topic or name, QOS[t.qos],
                                 event_callbacks=_events(PublisherEventCallbacks))


def subscription(node, name, callback, topic=None, raw=False, msg_type=None):
    """raw: the callback gets the serialised bytes (messages.Layout reads them)."""
    t = _row(name)
    return node.create_subscription(msg_type or msg_class(t.type), topic or name, callback, QOS[t.qos], raw=raw,
                                    event_callbacks=_events(SubscriptionEventCallbacks))


def graph_of(cfg):
    task = cfg["mixer"]["task"]
    return "base" if task == "robot" and cfg["robot_sim"]["interface"] == "base" else task


def default_topics(cfg):
    """What the recorder records unless told otherwise: the graph's topics, /clock and the poses
    of the objects left out."""
    adaptive = cfg["mixer"]["combination"] == "adaptive"
    g = graph_of(cfg)
    return [t.name for t in TOPICS if t.graph == g and t.record and (not t.when or adaptive)]


def _qos_text(key):
    return QOS_TEXT.get(key, key)


def doc_table(graph, namespace):
    """docs/INTERFACE.md's table of one graph's topics."""
    rows = ["| topic | type | publisher → subscribers | QoS | content |", "|---|---|---|---|---|"]
    for t in TOPICS:
        if t.graph == graph and not t.when:  # the other combinations' topics: their own paragraph
            full = t.name if t.name.startswith("/") else f"{namespace}/{t.name}"
            rows.append(f"| `{full}` | `{t.type}` | {t.publisher} → {t.subscribers} | {_qos_text(t.qos)} | {t.content} |")
    return rows
