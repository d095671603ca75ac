import os

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CONFIG = os.path.join(ROOT, "config")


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


ROS_FILES = {"test_graph.py", "test_ros_face.py", "test_robot_graph.py", "test_ros2_run.py", "test_bridge_graph.py"}


def pytest_collection_modifyitems(items):
    for item in items:
        if item.path.name in ROS_FILES:
            item.add_marker(pytest.mark.ros)
