"""A launch-free harness: start a graph from an experiment file, each node its own OS process in
its own ROS domain with localhost-only discovery; wait until it is connected; publish, record
and wait for conditions; stop every process (SIGINT, then SIGKILL) even when a test fails.

    from dual_learner.tools.harness import Graph
    with Graph("config/paper.yaml", overrides={"cartpole_sim.max_trials": 5}) as g:
        trials = g.record("trial_summary", String)
        g.wait_for(lambda: g.run_summary() is not None, timeout=120)
"""
import contextlib
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time

import yaml

from .. import tasks

LEARNER_NODES = ("ico_learner", "actor_critic", "mixer")
DOMAIN_IDS = range(1, 101)  # 0 is every ROS process's default; ids above 101 collide with ports
_LOCKS = os.path.join(tempfile.gettempdir(), "dual_learner_ros_domains")

RESEND_S = 5.0  # how long a graph waits for a service's answer before it asks again (answer)


def claim_domain():
    """A ROS domain that no other harness on this machine holds: (id, lock). The lock is an
    flock on a file per domain, held by this process until `release_domain` or its exit (the
    kernel drops it with the process, also after a crash or SIGKILL).
    The search starts after the domain claimed last on this machine (a shared cursor file), so
    that consecutive graphs never share a domain: a graph's nodes leave with os._exit
    (runtime.leave_now) and a SIGKILLed node leaves Fast DDS's shared-memory ports of its domain
    behind, which the next participants on the same ports must find and clean up."""
    import fcntl
    os.makedirs(_LOCKS, exist_ok=True)
    cursor = os.open(os.path.join(_LOCKS, "cursor"), os.O_CREAT | os.O_RDWR, 0o666)
    try:
        fcntl.flock(cursor, fcntl.LOCK_EX)  # one claim at a time on the machine
        try:
            last = int(os.pread(cursor, 16, 0).decode().strip() or -1)
        except ValueError:
            last = -1
        for i in range(1, len(DOMAIN_IDS) + 1):
            dom = DOMAIN_IDS[(last - DOMAIN_IDS.start + i) % len(DOMAIN_IDS)]
            fd = os.open(os.path.join(_LOCKS, f"{dom}.lock"), os.O_CREAT | os.O_RDWR, 0o666)
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except OSError:
                os.close(fd)
                continue
            os.ftruncate(cursor, 0)
            os.pwrite(cursor, f"{dom}\n".encode(), 0)
            return dom, fd
    finally:
        os.close(cursor)  # drops the cursor's flock
    raise RuntimeError(f"every ROS domain {DOMAIN_IDS.start}-{DOMAIN_IDS.stop - 1} is held by a harness "
                       f"(locks in {_LOCKS})")


TEARDOWN_BOUND_S = 30.0  # the longest the harness node's teardown may take (see Graph._shutdown_ros)
# Parked harness nodes kept at most (see _Parked); the oldest beyond it is torn down. The suite's 71
# graphs needed 23 beside two CPU hogs (their domains empty later), so none is; each holds one of
# DOMAIN_IDS' 100 domains.
MAX_PARKED = 32


class _Parked:
    """The harness nodes of stopped graphs kept alive in this process (Graph(park=True), the test
    fixture), for a later graph in the same namespace: tearing down a node and its context, once
    per graph, rarely segfaults inside the middleware (seen once in a CI run, in rclpy's
    destroy_node of the node handle), and a test process that starts many graphs meets it. A parked
    node keeps its context, domain and lock; the entities a graph made on it are destroyed at
    the park. It is taken again only once its graph holds no node but itself: the last graph's
    nodes leave without the middleware's teardown, so their participants stay in the parked one's
    discovery until their lease expires, and a graph that counted their publishers would start
    unconnected. A process with parked nodes leaves by exit_keeping_parked."""

    def __init__(self):
        self.entries = []  # (namespace, domain_id, lock, ctx, node, executor, baseline), oldest first

    def park(self, entry):
        self.entries.append(entry)
        while len(self.entries) > MAX_PARKED:
            ns, dom, lock, ctx, node, executor, _ = self.entries.pop(0)
            if _teardown(ctx, node, executor, dom):
                release_domain(lock)

    def take(self, namespace):
        for i, e in enumerate(self.entries):
            ns, node = e[0], e[4]
            if ns == namespace and not [n for n in node.get_node_names_and_namespaces() if n != ("harness", ns)]:
                return self.entries.pop(i)
        return None


_PARKED = _Parked()


def exit_keeping_parked(status):
    """Leave the process at once with `status` if harness nodes are parked (no middleware teardown
    at the interpreter's exit either); else return."""
    if _PARKED.entries:
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(status)


def _entities(node):
    return {"publisher": set(node.publishers), "subscription": set(node.subscriptions),
            "client": set(node.clients), "service": set(node.services), "timer": set(node.timers),
            "guard_condition": set(node.guards)}


def _teardown(ctx, node, executor, domain_id):
    """A harness node's teardown, bounded: Fast DDS can deadlock while it deletes a writer (its
    event thread and a listener wait for the participant's discovery mutex; seen once in a
    loaded CI run; eProsima/Fast-DDS#6502). A teardown that has not ended within
    TEARDOWN_BOUND_S is left behind in its thread, which keeps the participant alive, and
    its domain is not to be released. Returns whether the teardown ended."""
    def down():
        executor.shutdown()
        node.destroy_node()
        ctx.try_shutdown()
    t = threading.Thread(target=down, daemon=True, name="harness-teardown")
    t.start()
    t.join(TEARDOWN_BOUND_S)
    if t.is_alive():
        print(f"harness: the middleware's teardown of the harness node did not end within {TEARDOWN_BOUND_S:.0f} s "
              f"(a Fast DDS deadlock); left behind, ROS domain {domain_id} kept", file=sys.stderr, flush=True)
        return False
    return True


def release_domain(fd):
    if fd is not None:
        os.close(fd)  # closing the descriptor drops the flock


@contextlib.contextmanager
def held_domain():
    """A claimed ROS domain id for the block (processes started in it, a test's own context)."""
    dom, fd = claim_domain()
    try:
        yield dom
    finally:
        release_domain(fd)


def _die_with_parent():
    """In the child: SIGTERM when the harness process dies, however it dies (Linux)."""
    try:
        import ctypes
        ctypes.CDLL("libc.so.6", use_errno=True).prctl(1, signal.SIGTERM)  # PR_SET_PDEATHSIG
    except OSError:
        pass


class Recorder(list):
    """Messages of one topic, as they arrive."""


class Graph:
    def __init__(self, params_file, overrides=None, namespace=None, nodes=None, domain_id=None,
                 installed_prefix=None, log_dir=None, record=None, park=False):
        """params_file: a file, or a list applied in order (an overlay after its base). record: a
        folder (new) into which the `recorder` node writes the run as a rosbag2 bag. log_dir: where
        the nodes' logs and the resolved parameters go; without it a temporary folder, removed when
        a `with Graph(...)` block ends without an error (kept, and named on stderr, after one).
        park: at its stop the harness's own node is kept for a later graph of this process, and
        one kept earlier is taken if it can be (_Parked; the process then leaves by
        exit_keeping_parked)."""
        from .. import config
        cfg = config.load(params_file)
        self._own_dir = log_dir is None
        self.log_dir = log_dir or tempfile.mkdtemp(prefix="dual_learner_graph_")
        os.makedirs(self.log_dir, exist_ok=True)
        self.sim = config.sim_section(cfg)
        # The simulator waits for the harness's trial_summary subscriber before its first step, and
        # writes its run summary to a file too: a run never starts or ends unseen by the harness.
        self._summary_file = os.path.join(self.log_dir, "run_summary.json")
        self.record_dir = record
        overrides = {f"{self.sim}.wait_subscribers": 1 + (record is not None),
                     f"{self.sim}.run_summary_file": self._summary_file, **(overrides or {})}
        cfg = cfg.with_overrides(overrides)
        self.cfg = cfg
        # Every node reads the fully resolved experiment: nothing depends on how the files overlay.
        self.params_file = os.path.join(self.log_dir, "params.yaml")
        with open(self.params_file, "w") as f:
            yaml.safe_dump(config.to_dict(cfg), f, sort_keys=False)
        # The task's simulator (cartpole_sim or robot_sim), in a namespace named after the task.
        self.namespace = namespace or "/" + cfg["mixer"]["task"]
        use = {"ico_learner": cfg["mixer"]["use_ico"], "actor_critic": cfg["mixer"]["use_rl"]}
        bridge = ["base_bridge"] if self.sim == "robot_sim" and cfg["robot_sim"]["interface"] == "base" else []
        self.nodes = (list(nodes) if nodes is not None
                      else [self.sim] + bridge + [n for n in LEARNER_NODES if use.get(n, True)])
        if record is not None:
            self.nodes.append("recorder")
        self._domain_lock = None
        self._park = park and domain_id is None
        self._reused = _PARKED.take(self.namespace) if self._park else None
        if self._reused is not None:
            domain_id, self._domain_lock = self._reused[1], self._reused[2]
        elif domain_id is None:
            domain_id, self._domain_lock = claim_domain()
        self.domain_id = domain_id
        self.installed_prefix = installed_prefix
        self.procs = {}
        self.env = dict(os.environ, ROS_DOMAIN_ID=str(self.domain_id), ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST",
                        PYTHONUNBUFFERED="1")
        if installed_prefix:
            # What sourcing the workspace's setup script would add.
            site = os.path.join(installed_prefix, "lib", f"python{sys.version_info[0]}.{sys.version_info[1]}",
                                "site-packages")
            self.env["PYTHONPATH"] = os.pathsep.join(p for p in (site, self.env.get("PYTHONPATH")) if p)
            self.env["AMENT_PREFIX_PATH"] = os.pathsep.join(
                p for p in (installed_prefix, self.env.get("AMENT_PREFIX_PATH")) if p)
        self._ctx = self._node = self._executor = None

    # -- processes ---------------------------------------------------------------------------
    def command(self, name):
        task = tasks.of(self.cfg)
        exe_name, extra = name, []
        if name == self.sim and not task.executable:
            exe_name, extra = "task_sim", [task.name]  # a task without an executable of its own
        if self.installed_prefix:
            exe = [os.path.join(self.installed_prefix, "lib", "dual_learner", exe_name)] + extra
        else:
            exe = [sys.executable, "-m", f"dual_learner.nodes.{exe_name}"] + extra
        args = ["--ros-args", "--params-file", self.params_file, "-r", f"__ns:={self.namespace}"]
        if name == "recorder":
            args += ["-p", f"output:={os.path.abspath(self.record_dir)}"]
        return exe + args

    def start_node(self, name):
        log = open(os.path.join(self.log_dir, f"{name}.log"), "ab")
        self.procs[name] = subprocess.Popen(self.command(name), env=self.env, stdout=log, stderr=subprocess.STDOUT,
                                            start_new_session=True, preexec_fn=_die_with_parent)
        log.close()
        return self.procs[name]

    def start(self):
        self._init_ros()
        for n in self.nodes:
            if n != self.sim:
                self.start_node(n)
        if self.sim in self.nodes:
            self.start_node(self.sim)
        if "PYTEST_CURRENT_TEST" in os.environ:  # shown with a failing test's output: which graph, where
            print(f"harness: {', '.join(self.nodes)} on ROS domain {self.domain_id}, logs in {self.log_dir}",
                  file=sys.stderr, flush=True)
        return self

    def log(self, name):
        with open(os.path.join(self.log_dir, f"{name}.log"), errors="replace") as f:
            return f.read()

    def kill(self, name, sig=signal.SIGKILL):
        p = self.procs[name]
        p.send_signal(sig)
        p.wait(10)

    def stop(self, grace=5.0):
        """SIGINT every process, SIGKILL what is left after `grace` seconds; nothing stays behind."""
        for p in self.procs.values():
            if p.poll() is None:
                try:
                    os.killpg(p.pid, signal.SIGINT)
                except ProcessLookupError:
                    pass
        deadline = time.monotonic() + grace
        for p in self.procs.values():
            try:
                p.wait(max(0.0, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                try:
                    os.killpg(p.pid, signal.SIGKILL)
                except ProcessLookupError:
                    pass
                p.wait(5)
        if self._shutdown_ros():
            release_domain(self._domain_lock)  # else the domain stays held: its participant lives on
        self._domain_lock = None

    def __enter__(self):
        return self.start()

    def __exit__(self, exc_type, *exc):
        self.stop()
        if self._own_dir:
            if exc_type is None:
                shutil.rmtree(self.log_dir, ignore_errors=True)
            else:
                print(f"harness: the nodes' logs are kept in {self.log_dir}", file=sys.stderr)

    # -- the harness's own ROS node ----------------------------------------------------------
    def _init_ros(self):
        import rclpy
        from rclpy.executors import SingleThreadedExecutor
        os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
        if self._reused is not None:
            self._ctx, self._node, self._executor, self._baseline = self._reused[3:]
            self._reused = None
        else:
            self._ctx = rclpy.Context()
            rclpy.init(context=self._ctx, domain_id=self.domain_id)
            self._node = rclpy.create_node("harness", namespace=self.namespace, context=self._ctx)
            self._executor = SingleThreadedExecutor(context=self._ctx)
            self._executor.add_node(self._node)
            self._baseline = _entities(self._node)
        self._run_summary = None
        from std_msgs.msg import String

        from ..nodes.topics import LATCHED_QOS
        self._node.create_subscription(String, "run_summary", self._on_run, LATCHED_QOS)
        self._recorders = {}
        self.trials = self.record("trial_summary", String)

    def _on_run(self, msg):
        self._run_summary = json.loads(msg.data)

    def _shutdown_ros(self):
        """The harness node's teardown (bounded, _teardown), or its park (_Parked). Returns whether
        the domain may be released."""
        if self._ctx is None:
            if self._reused is not None:  # never started: the parked node goes back
                _PARKED.park(self._reused)
                self._reused = None
                return False
            return True
        ctx, node, executor = self._ctx, self._node, self._executor
        self._ctx = None
        if self._park:
            for kind, had in self._baseline.items():
                for e in _entities(node)[kind] - had:
                    getattr(node, f"destroy_{kind}")(e)
            _PARKED.park((self.namespace, self.domain_id, self._domain_lock, ctx, node, executor, self._baseline))
            return False
        return _teardown(ctx, node, executor, self.domain_id)

    @property
    def node(self):
        return self._node

    def spin(self, seconds=0.05):
        self._executor.spin_once(timeout_sec=seconds)

    def wait_for(self, predicate, timeout=30.0, what="condition"):
        """Spin until predicate() is true; TimeoutError (with the nodes' exit codes) if not."""
        deadline = time.monotonic() + timeout
        while not predicate():
            if time.monotonic() > deadline:
                codes = {n: p.poll() for n, p in self.procs.items()}
                raise TimeoutError(f"{what} not reached in {timeout} s on ROS domain {self.domain_id} (node exit "
                                   f"codes: {codes}; logs in {self.log_dir})\n" + self.stacks())
            self.spin(0.05)

    def answer(self, ask, what, timeout=60.0, resend=True):
        """The answer to a request that ask() sends (a future), sent again every RESEND_S while none
        came: Fast DDS drops a service's response when the client's response reader has not matched
        the server yet ("failed to send response (timeout): client will not receive response"),
        although the request arrived (seen in clean-clone CI runs, once a parameter request)."""
        deadline = time.monotonic() + timeout
        future = ask()
        while True:
            try:
                self.wait_for(future.done, min(RESEND_S, deadline - time.monotonic()) if resend else timeout, what)
                return future.result()
            except TimeoutError:
                if not resend or time.monotonic() >= deadline:
                    raise
                future = ask()

    def stacks(self, lines=40):
        """Each live node's Python stacks (faulthandler on SIGUSR1, nodes/__init__.py) and the end
        of its log: where a graph that does not get on is stuck."""
        live = [n for n, p in self.procs.items() if p.poll() is None]
        for n in live:
            with contextlib.suppress(ProcessLookupError):
                os.kill(self.procs[n].pid, signal.SIGUSR1)
        time.sleep(1.0)  # the dump is written from a C handler, at once; its log reaches the file
        out = []
        for n in self.procs:
            try:
                tail = self.log(n).splitlines()[-lines:]
            except OSError:
                tail = ["(no log)"]
            out.append(f"--- {n} ({'alive' if n in live else 'exited'}), last {len(tail)} lines of its log:")
            out += tail
        return "\n".join(out)

    def record(self, topic, msg_type, qos=None):
        """The messages of a topic, as they arrive. trial_summary is recorded from the start (the
        simulator waits for that subscriber), so asking for it returns the same, complete list."""
        from ..nodes.topics import deep_qos, qos_for
        key = (topic, msg_type, id(qos) if qos is not None else None)
        if key not in self._recorders:
            rec = self._recorders[key] = Recorder()
            self._node.create_subscription(msg_type, topic, rec.append, qos or deep_qos(qos_for(topic)))
        return self._recorders[key]

    def publisher(self, topic, msg_type, qos=None):
        from ..nodes.topics import qos_for
        return self._node.create_publisher(msg_type, topic, qos or qos_for(topic))

    def stand_in_for_learners(self):
        """For a graph of the simulator alone: the learners' outputs as the simulator waits for them
        before its first step (a publisher and the mixer's subscriber of o_ico / o_rl); the test
        itself subscribes to observation and publishes command."""
        from sensor_msgs.msg import JointState

        from ..nodes.topics import STEP_QOS
        for topic, on in (("o_ico", self.cfg["mixer"]["use_ico"]), ("o_rl", self.cfg["mixer"]["use_rl"])):
            if on:
                self._node.create_publisher(JointState, topic, STEP_QOS)
                self._node.create_subscription(JointState, topic, lambda _m: None, STEP_QOS)

    def count_publishers(self, topic):
        return self._node.count_publishers(self._node.resolve_topic_name(topic))

    def count_subscribers(self, topic):
        return self._node.count_subscribers(self._node.resolve_topic_name(topic))

    def wait_connected(self, timeout=180.0):
        """Every node's publishers are seen: the graph is discovered."""
        need = ["observation", "command"] + [t for t, n in (("o_ico", "ico_learner"), ("o_rl", "actor_critic"))
                                              if n in self.nodes]
        self.wait_for(lambda: all(self.count_publishers(t) >= 1 for t in need), timeout, "graph connected")

    def run_summary(self):
        """The run summary: from its topic, or from the simulator's file once it has ended."""
        if self._run_summary is None and os.path.exists(self._summary_file):
            with open(self._summary_file) as f:
                self._run_summary = json.load(f)
        return self._run_summary

    def topics(self):
        return dict(self._node.get_topic_names_and_types())


def _fixture():
    import pytest

    @pytest.fixture
    def ros_graph(tmp_path):
        """Factory of started graphs; every one is stopped when the test ends, pass or fail. Their
        logs go to the test's own temporary folder."""
        graphs = []

        def make(*args, **kwargs):
            kwargs.setdefault("log_dir", str(tmp_path / f"graph_{len(graphs)}"))
            kwargs.setdefault("park", True)
            g = Graph(*args, **kwargs)
            graphs.append(g)
            return g.start()
        yield make
        for g in graphs:
            g.stop()
    return ros_graph


try:
    ros_graph = _fixture()
except ImportError:  # pytest is only needed for the fixture
    pass
