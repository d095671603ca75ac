"""Lockstep rate of the four-process graphs (not a test), each beside a bare rclpy chain of the
same hops measured in the same run: source -> two echoes -> joiner -> source, with the graph's
message types, QoS and contents (dual_learner/tools/bare_chain.py). The machine's speed drifts by
tens of percent within minutes, so the measurements are interleaved in rounds and every ratio is
of a graph and the chain measured next to it.

    python scripts/bench_graph.py [--seconds 15] [--rounds 3]
    python scripts/bench_graph.py --ab ../other-checkout [--rounds 4]   # this code / other, paired

--ab runs the cart-pole graph of this checkout and of another one alternately (A B B A ...) on
both executors and prints this / other per pair: the measure of one change to the nodes.
--set / --other-set give parameters to this side or the other (`--ab . --other-set
cartpole_sim.state_every=1000000`: the cost of joint_states each step).
"""
import argparse
import os
import statistics
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))

from dual_learner.nodes.topics import TYPES, msg_class, qos_for  # noqa: E402
from dual_learner.tools.harness import Graph, held_domain  # noqa: E402

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
# What is measured beside the chain: (label, task, topics listened to).
GRAPHS = [("cart-pole graph", "cartpole", ()), ("cart-pole graph, joint_states listened to", "cartpole", ("joint_states",)),
          ("robot graph", "robot", ()), ("robot graph, odom and ir listened to", "robot", ("odom", "ir"))]
TASKS = {  # the experiment file and what keeps its run going for the whole window
    "cartpole": ("paper.yaml", {"cartpole_sim.max_trials": 100000, "cartpole_sim.init_x": 0.0,
                                "cartpole_sim.init_theta_deg": 0.0}),
    "robot": ("robot.yaml", {"robot_sim.max_trials": 100000, "robot_sim.stop_on_success": False}),
}


def graph_rate(seconds, task="cartpole", executor="events", extra=None, tree=None, listen=()):
    """Steps per second from /clock (the simulator's time, published every clock_every steps), so
    that the measurement neither depends on trials ending nor adds a per-step subscriber to the
    graph. tree: another checkout whose nodes to run (its package first on the path). listen:
    topics this process subscribes to (as a tool would; the simulator sends its state messages
    only to a subscriber)."""
    from rosgraph_msgs.msg import Clock
    file, keep = TASKS[task]
    saved, cwd = dict(os.environ), os.getcwd()
    os.environ["DUAL_LEARNER_EXECUTOR"] = executor
    if tree:
        os.environ["PYTHONPATH"] = os.pathsep.join(p for p in (os.path.abspath(tree), saved.get("PYTHONPATH")) if p)
        os.chdir(tree)  # (`python -m` puts the working directory first on the nodes' path)
    try:
        with Graph(os.path.join(tree or ROOT, "config", file), overrides={**keep, **(extra or {})}) as g:
            dt = g.cfg[f"{task}_sim"]["dt"]
            marks = []
            g.node.create_subscription(Clock, "/clock", lambda m: marks.append(
                (time.monotonic(), m.clock.sec + 1e-9 * m.clock.nanosec)), 100)
            heard = {t: [0] for t in listen}
            for t in listen:
                def count(_raw, n=heard[t]):
                    n[0] += 1
                g.node.create_subscription(msg_class(TYPES[t]), t, count, qos_for(t), raw=True)
            g.wait_for(lambda: len(marks) >= 20, 120, "graph running")
            t0, s0 = marks[-1]
            g.wait_for(lambda: marks[-1][0] - t0 >= seconds, seconds + 60, "the measuring window")
            t1, s1 = marks[-1]
            if any(n[0] < (s1 - s0) / dt / 2 for n in heard.values()):
                raise RuntimeError(f"the listened topics were not sent every step: {heard}")
            return (s1 - s0) / dt / (t1 - t0)
    finally:
        os.chdir(cwd)
        os.environ.clear()
        os.environ.update(saved)


def bare_rate(seconds, executor="default", shape="graph"):
    with held_domain() as dom:
        env = dict(os.environ, ROS_DOMAIN_ID=str(dom), ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST")
        mod = [sys.executable, "-m", "dual_learner.tools.bare_chain"]
        kind = ["--executor", executor, "--shape", shape]
        others = [subprocess.Popen(mod + [r] + kind, env=env, cwd=ROOT) for r in ("echo_a", "echo_b", "join")]
        try:
            out = subprocess.run(mod + ["source", str(seconds)] + kind, env=env, cwd=ROOT, capture_output=True,
                                 text=True, timeout=seconds + 60).stdout
        finally:
            for p in others:
                p.terminate()
                p.wait(10)
    n, t = out.split()[2], out.split()[6]
    return int(n) / float(t)


EXECUTORS = (("events", "events", "EventsExecutor"), ("single", "default", "default executor"))


def stats(xs):
    return f"median {statistics.median(xs):.2f} (range {min(xs):.2f}-{max(xs):.2f}, {len(xs)} rounds)"


def against_bare(args):
    rates = {}
    for r in range(args.rounds):
        for g_exe, b_exe, exe in EXECUTORS:
            runs = [(("bare chain", exe), lambda: bare_rate(args.seconds, b_exe))]
            runs += [((label, exe), lambda t=task, ls=listen: graph_rate(args.seconds, t, g_exe, listen=ls))
                     for label, task, listen in GRAPHS if task in args.tasks]
            if args.shape_one:
                runs.append((("bare chain, one number a message", exe), lambda: bare_rate(args.seconds, b_exe, "one")))
            for key, fn in runs:
                rates.setdefault(key, []).append(fn())
        print(f"round {r + 1}: " + ", ".join(f"{k[0]} ({k[1]}) {v[-1]:.0f}" for k, v in rates.items()), flush=True)
    print()
    for _, _, exe in EXECUTORS:
        bare = rates[("bare chain", exe)]
        print(f"{exe}: bare chain, the graph's messages {statistics.median(bare):6.0f} round trips/s")
        for key, xs in rates.items():
            if key[1] == exe and key[0] != "bare chain":
                unit = "round trips/s" if key[0].startswith("bare") else "steps/s"
                print(f"{exe}: {key[0]} {statistics.median(xs):6.0f} {unit}; / bare chain "
                      f"{stats([a / b for a, b in zip(xs, bare)])}")


def ab(args):
    ratios = {}
    for r in range(args.rounds):
        order = (None, args.ab) if r % 2 == 0 else (args.ab, None)
        for exe, _, label in EXECUTORS:
            got = {tree: graph_rate(args.seconds, "cartpole", exe, extra=args.set if tree is None else args.other_set,
                                    tree=tree) for tree in order}
            ratios.setdefault(label, []).append(got[None] / got[args.ab])
            print(f"round {r + 1}, {label}: this {got[None]:.0f}, other {got[args.ab]:.0f} steps/s, "
                  f"this / other {ratios[label][-1]:.3f}", flush=True)
    for label, xs in ratios.items():
        print(f"{label}: this / other {stats(xs)}")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seconds", type=float, default=15.0)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--tasks", nargs="+", default=["cartpole", "robot"], choices=sorted(TASKS))
    ap.add_argument("--shape-one", action="store_true", help="also the chain with one number in each message")
    ap.add_argument("--ab", metavar="CHECKOUT", help="compare this checkout's cart-pole graph with another's")
    ap.add_argument("--set", nargs="+", default=[], metavar="KEY=VALUE", help="parameters of this side (--ab)")
    ap.add_argument("--other-set", nargs="+", default=[], metavar="KEY=VALUE", help="parameters of the other side")
    args = ap.parse_args()
    import yaml
    for k in ("set", "other_set"):
        setattr(args, k, {a.partition("=")[0]: yaml.safe_load(a.partition("=")[2]) for a in getattr(args, k)})
    if args.ab:
        if not os.path.isdir(os.path.join(args.ab, "dual_learner")):
            ap.error(f"{args.ab}: not a checkout of dual_learner")
        ab(args)
    else:
        against_bare(args)


if __name__ == "__main__":
    main()
