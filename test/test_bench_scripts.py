"""make bench's script still runs against the package as it is (its speed is measured by running
it, never here): each measurement on a tiny problem, checking what it returns."""
import os
import sys

import pytest

from dual_learner import config

from .conftest import ROOT

sys.path.insert(0, os.path.join(ROOT, "scripts"))
bench = pytest.importorskip("bench_engine")


def test_the_engine_benchmark_measures_a_sweep_and_the_double_pole():
    cfg = config.load(os.path.join(ROOT, "config", "paper.yaml")).with_overrides(
        {"cartpole_sim.max_trials": 3, "cartpole_sim.max_trial_steps": 200})
    rate, lanes, util = bench.sweep_rate(cfg, 1, chunk=4, n_theta=2, n_x=2, runs=1)
    assert rate > 0 and 0 < lanes <= 1 and 0 < util <= 1.5
    rates = bench.double_pole_rates(cfg, runs=2, steps=1000)
    assert len(rates) == 4 and all(r > 0 for r in rates)
