"""Lockstep rate of the four-process cart-pole graph (not a test), beside a bare rclpy chain of
the same hops measured in the same run: source -> two echoes -> joiner -> source."""
import argparse
import os
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))

from dual_learner.tools.harness import Graph, held_domain  # noqa: E402

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")


def graph_rate(seconds, extra=None, executor="events"):
    """Steps per second from /clock (the simulator's time, published every clock_every steps), so
    that the measurement neither depends on trials ending (from (0, 0) one trial can last 50,000
    steps) nor adds a per-step subscriber to the graph."""
    from rosgraph_msgs.msg import Clock
    os.environ["DUAL_LEARNER_EXECUTOR"] = executor
    with Graph(os.path.join(ROOT, "config", "paper.yaml"),
               overrides={"cartpole_sim.max_trials": 100000, "cartpole_sim.init_x": 0.0,
                          "cartpole_sim.init_theta_deg": 0.0, **(extra or {})}) as g:
        dt = g.cfg["cartpole_sim"]["dt"]
        marks = []
        g.node.create_subscription(Clock, "/clock", lambda m: marks.append(
            (time.monotonic(), m.clock.sec + 1e-9 * m.clock.nanosec)), 100)
        g.wait_for(lambda: len(marks) >= 20, 90, "graph running")
        t0, s0 = marks[-1]
        g.wait_for(lambda: marks[-1][0] - t0 >= seconds, seconds + 60, "the measuring window")
        t1, s1 = marks[-1]
        return (s1 - s0) / dt / (t1 - t0)


def bare_rate(seconds, executor="default"):
    with held_domain() as dom:
        return _bare_rate(seconds, executor, dom)


def _bare_rate(seconds, executor, dom):
    env = dict(os.environ, ROS_DOMAIN_ID=str(dom), ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST")
    mod = [sys.executable, "-m", "dual_learner.tools.bare_chain"]
    kind = ["--executor", executor]
    others = [subprocess.Popen(mod + [r] + kind, env=env, cwd=ROOT) for r in ("echo_a", "echo_b", "join")]
    try:
        out = subprocess.run(mod + ["source", str(seconds)] + kind, env=env, cwd=ROOT, capture_output=True, text=True,
                             timeout=seconds + 60).stdout
    finally:
        for p in others:
            p.terminate()
            p.wait(10)
    n, t = out.split()[2], out.split()[6]
    return int(n) / float(t)


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--seconds", type=float, default=15.0)
    args = ap.parse_args()
    bare = bare_rate(args.seconds)
    bare_ev = bare_rate(args.seconds, "events")
    graph = graph_rate(args.seconds)
    lean = graph_rate(args.seconds, {"cartpole_sim.state_every": 10})
    single = graph_rate(args.seconds, executor="single")
    print(f"bare 4-process rclpy chain, rclpy.spin (default executor): {bare:6.0f} round trips/s")
    print(f"bare 4-process rclpy chain, EventsExecutor               : {bare_ev:6.0f} round trips/s")
    print(f"lockstep graph (EventsExecutor), joint_states each step  : {graph:6.0f} steps/s "
          f"({graph / 100:.1f}x real time), graph / bare = {graph / bare:.2f} (goal >= 1.0), "
          f"graph / bare on EventsExecutor = {graph / bare_ev:.2f}")
    print(f"lockstep graph (EventsExecutor), joint_states every 10   : {lean:6.0f} steps/s, "
          f"graph / bare = {lean / bare:.2f}")
    print(f"lockstep graph (SingleThreadedExecutor), each step       : {single:6.0f} steps/s, "
          f"graph / bare = {single / bare:.2f}")


if __name__ == "__main__":
    main()
