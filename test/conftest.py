import os
import re

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CONFIG = os.path.join(ROOT, "config")

# Fast DDS's own log lines, in colour even into a pipe ("<time> [RTPS_TRANSPORT_SHM Error] Failed
# init_port fastdds_port7013: open_and_lock_file failed -> Function open_port_internal"): the
# middleware's, not ours. Two CI runs on a busy machine had it before our one-line errors.
_COLOUR = re.compile(r"\x1b\[[0-9;]*m")
_MIDDLEWARE = re.compile(r"\[RTPS_[A-Z_]+ (Error|Warning|Info)\]")


def stderr_lines(text):
    """A node's stderr as its non-empty lines, without the middleware's own log lines."""
    lines = (_COLOUR.sub("", x) for x in text.splitlines())
    return [x for x in lines if x.strip() and not _MIDDLEWARE.search(x)]


@pytest.fixture(scope="session")
def paper_cfg():
    from dual_learner import config
    return config.load(os.path.join(CONFIG, "paper.yaml"))


@pytest.fixture(scope="session")
def authors_cfg():
    from dual_learner import config
    from dual_learner.cli import preset_paths
    return config.load(preset_paths("authors_code"))


@pytest.fixture
def ros_domain():
    """A ROS domain id no other harness on the machine holds, for the test's own processes."""
    from dual_learner.tools.harness import held_domain
    with held_domain() as dom:
        yield dom


def pytest_sessionstart(session):
    """On a cold cache the engine's kernels are compiled in a background process (dual_learner.warm,
    niced) while the first tests run, as `dual-learner paper` does: on two cores the suite's first
    run otherwise compiled them one after another inside the tests that first called them. The
    first test (test_bench_scripts) compiles the lanes itself, so they come last here: the two
    cores then compile different kernels (its cold time 179 s -> 118 s)."""
    from dual_learner import warm
    parts = warm.uncached()
    parts.sort(key=lambda p: p == "cartpole.lanes")
    session.config._warm = warm.start(parts)


def pytest_sessionfinish(session, exitstatus):
    from dual_learner import warm
    warm.stop(getattr(session.config, "_warm", None))
    session.config._exitstatus = int(exitstatus)


@pytest.hookimpl(trylast=True)
def pytest_unconfigure(config):
    """The graph tests' harness nodes are parked (tools/harness.py, _Parked): the process leaves
    without their middleware teardown, once everything else has been reported."""
    import sys
    if "dual_learner.tools.harness" in sys.modules:
        sys.modules["dual_learner.tools.harness"].exit_keeping_parked(getattr(config, "_exitstatus", 1))


ROS_FILES = {"test_graph.py", "test_gym_task.py", "test_ros_face.py", "test_robot_graph.py", "test_ros2_run.py", "test_bridge_graph.py"}


@pytest.fixture(scope="session")
def compiled_kernels():
    """The nodes' numba kernels compiled (into the shared on-disk cache) once, in this process,
    before the first graph test: from a cold cache every node of a graph would otherwise compile
    the same kernels at once (about 35 s alone, minutes for four processes on two busy cores),
    inside the test's own timeouts."""
    import time

    from dual_learner import config, roles
    t = time.perf_counter()
    for name, short in (("paper.yaml", {"cartpole_sim.max_trials": 2, "cartpole_sim.max_trial_steps": 20}),
                        ("robot.yaml", {"robot_sim.max_trials": 2, "robot_sim.max_trial_time": 1.0,
                                        "robot_sim.check_after": "every", "robot_sim.check_headings_deg": [0.0]})):
        roles.run_in_process(config.load(os.path.join(CONFIG, name)).with_overrides(short))
    return time.perf_counter() - t


@pytest.fixture(autouse=True)
def _kernels_before_graphs(request):
    if request.node.get_closest_marker("ros") is not None:
        request.getfixturevalue("compiled_kernels")


def pytest_collection_modifyitems(items):
    for item in items:
        if item.path.name in ROS_FILES:
            item.add_marker(pytest.mark.ros)
