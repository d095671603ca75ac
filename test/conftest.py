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
    return config.load(os.path.join(CONFIG, "authors_code.yaml"))
