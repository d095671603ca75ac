"""Where each node of the lockstep cart-pole graph spends a step (not a test). While the graph
runs, py-spy samples every node process without stopping it (its Python frames, only while it
holds the GIL: its thread is working, not waiting) and /proc gives each process's CPU time; each
sample is put in one category by its innermost frame that names one. Prints, per node,
microseconds per step: CPU (all threads, from /proc) and, of the main thread's GIL-held time, each
category. Time in C++ shows under the Python frame that called it: rclpy's deserialisation runs
inside the executor's C++, and is seen only by the message classes' Python it calls (JointState,
Header, Time outside any callback of the node: "read"); the rest of it stays under "executor".
(py-spy's native sampling stops each process per sample, which slowed the graph twentyfold.)

    python scripts/profile_graph.py [--seconds 10] [--executor events|single] [--tree CHECKOUT]

--tree profiles another checkout's nodes (its package first on the path): the "before" of a
change. Sampling slows the graph by some per cent; compare the categories, not the rates.
"""
import argparse
import collections
import os
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))

from dual_learner.tools.harness import Graph  # noqa: E402

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
# (category, substrings of a frame); the innermost frame with a match decides.
RULES = [
    ("executor (wait set, take, dispatch)", ("nodes/runtime.py", "Context.ok", "rclpy/executors.py",
                                             "events_executor")),
    ("read (deserialise, parse)", ("convert_to_py", "deserialize", "rmw_take", "_take", "take_message",
                                   "read_labelled", "ObservationReader.read", "Layout.decode", "parse_observation")),
    ("encode (convert, serialise)", ("convert_from_py", "cdr_serialize", "serializeROSmessage", "Layout.encode",
                                     "observation_bytes")),
    ("send (rmw publish)", ("__rmw_publish", "rmw_publish", "Publisher.publish", "rcl_publish")),
    ("message building", ("labelled", "observation_msg", "JointState.", "Header.", "Time.__init__", "Clock.__init__",
                          "Odometry", "LaserScan", "odom_msg", "scan_msg", "trial_stats_msg", "json_msg")),
    ("the role's step", ("dual_learner/roles.py", "dual_learner/core/", "/sim.py", "/kernel.py", "Mixer.", "numba",
                         "pymunk", "Sim.")),
    ("/clock", ("TimeSource", "clock_callback", "set_ros_time_override")),
    ("node's own Python", ("dual_learner/nodes/", "/node.py", "task_sim.py")),
]
TCK = os.sysconf("SC_CLK_TCK")


def in_callback(outer):
    """Whether the frames outside one include a callback of the node (not just its spin loop)."""
    return any("dual_learner/" in f and not any(k in f for k in ("runtime.py", "main (", "<module>", "run_task_node"))
               for f in outer)


def classify(stack):
    frames = stack.split(";")
    for i in range(len(frames) - 1, -1, -1):
        for cat, keys in RULES:
            if any(k in frames[i] for k in keys):
                if cat == "message building" and not in_callback(frames[:i]):
                    return "read (deserialise, parse)"  # rclpy making the taken message
                return cat
    return "executor (wait set, take, dispatch)"


def cpu_seconds(pid):
    fields = open(f"/proc/{pid}/stat").read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / TCK


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seconds", type=float, default=10.0)
    ap.add_argument("--executor", default="events", choices=("events", "single"))
    ap.add_argument("--tree", help="another checkout whose nodes to profile")
    ap.add_argument("--rate", type=int, default=400, help="py-spy samples per second")
    ap.add_argument("--out", default="profile_graph", help="folder of the raw samples")
    args = ap.parse_args()
    spy = os.path.join(os.path.dirname(sys.executable), "py-spy")
    if not os.path.exists(spy):
        ap.exit(2, f"{ap.prog}: error: py-spy is not installed beside {sys.executable}: `make profile-graph` "
                   "installs it (the package's bench extra), or pip install py-spy\n")
    from rosgraph_msgs.msg import Clock
    os.environ["DUAL_LEARNER_EXECUTOR"] = args.executor
    if args.tree:
        os.environ["PYTHONPATH"] = os.path.abspath(args.tree)
        os.chdir(args.tree)  # (`python -m` puts the working directory first on the nodes' path)
    args.out = os.path.abspath(args.out)
    os.makedirs(args.out, exist_ok=True)
    with Graph(os.path.join(ROOT, "config", "paper.yaml"),
               overrides={"cartpole_sim.max_trials": 100000, "cartpole_sim.init_x": 0.0,
                          "cartpole_sim.init_theta_deg": 0.0}) as g:
        dt = g.cfg["cartpole_sim"]["dt"]
        marks = []
        g.node.create_subscription(Clock, "/clock", lambda m: marks.append(
            (time.monotonic(), m.clock.sec + 1e-9 * m.clock.nanosec)), 100)
        g.wait_for(lambda: len(marks) >= 20, 120, "graph running")
        spies = {n: subprocess.Popen([spy, "record", "--nonblocking", "--gil", "-r", str(args.rate), "-d",
                                      str(int(args.seconds)), "-f", "raw", "-o", os.path.join(args.out, f"{n}.txt"),
                                      "-p", str(p.pid)], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
                 for n, p in g.procs.items()}
        t0, s0 = marks[-1]
        c0 = {n: cpu_seconds(p.pid) for n, p in g.procs.items()}
        g.wait_for(lambda: all(s.poll() is not None for s in spies.values()), args.seconds + 60, "the samples")
        t1, s1 = marks[-1]
        c1 = {n: cpu_seconds(p.pid) for n, p in g.procs.items()}
    steps = (s1 - s0) / dt
    print(f"{steps / (t1 - t0):.0f} steps/s while sampled ({args.executor} executor"
          + (f", nodes of {args.tree}" if args.tree else "") + "); microseconds per step:")
    for n in spies:
        cats = collections.Counter()
        with open(os.path.join(args.out, f"{n}.txt")) as f:  # lines: frame;frame;... count
            for line in f:
                stack, _, count = line.rstrip().rpartition(" ")
                if "_arm_watchdog" in stack or "Thread._bootstrap" in stack:
                    continue  # the leave watchdog's thread (it waits in a read)
                cats[classify(stack)] += int(count)
        per = {c: 1e6 * k / args.rate / steps for c, k in cats.items()}
        print(f"  {n}: CPU {1e6 * (c1[n] - c0[n]) / steps:.0f}; GIL held {sum(per.values()):.0f}: "
              + ", ".join(f"{c} {v:.0f}" for c, v in sorted(per.items(), key=lambda kv: -kv[1])))


if __name__ == "__main__":
    main()
