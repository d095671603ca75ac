# The two set-up commands: `make demo` and `make test` create .venv and install everything.
VENV ?= .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed
# numba's compiled kernels are cached in ~/.cache/dual_learner/numba/<hash of the sources>: the
# package picks the folder itself (dual_learner/__init__.py), so make, the CLI and the nodes share it.

.PHONY: demo demo-robot test figures robot-figures bench bench-graph profile-graph compare clean

$(STAMP): setup.py setup.cfg package.xml
	test -x $(PY) || python3 -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e ".[ros,test]"
	touch $(STAMP)

# The cart-pole graph, four processes in lockstep, from (2.1 m, 11 deg) until a trial succeeds.
demo: $(STAMP)
	$(VENV)/bin/dual-learner-graph-demo --out results/graph_demo

# The robot graph (robot_sim in pymunk, the same learner nodes) until the success test passes;
# draws every trial's path. Run 10: the engine shows it passing after 5 trials (run 0 passes
# after 32; docs/REPORT.md).
demo-robot: $(STAMP)
	$(VENV)/bin/dual-learner-graph-demo --config robot_eq5_draw --run 10 --out results/robot_demo

# The robot's figures on the batch engine: the arena, Fig. 14 (3 learners x 50 runs), Figs. 15-20.
robot-figures: $(STAMP)
	$(VENV)/bin/dual-learner fig13 --out results/robot/fig13
	$(VENV)/bin/dual-learner fig14 --out results/robot/fig14
	$(VENV)/bin/dual-learner fig15 --out results/robot/fig15_20

# The batch engine: a reduced Fig. 6 map and the Fig. 7 comparison.
figures: $(STAMP)
	$(VENV)/bin/dual-learner demo --out results/demo

test: $(STAMP)
	$(VENV)/bin/ruff check dual_learner test launch scripts tools
	$(PY) -m pytest -q --durations=15 test

$(VENV)/.bench-installed: $(STAMP)
	$(PY) -m pip install --quiet -e ".[bench]"
	touch $@

bench: $(VENV)/.bench-installed
	$(PY) scripts/bench_engine.py

# Our learners against PPO and SAC (sbx) on the cart-pole and MuJoCo's pendulums: 250 runs, about
# 3 hours on 2 cores (3.5 core-hours, SAC's 3 of them), resumed where an interruption left it
# (dual_learner/compare.py); then the report's table. Its tests first, PPO's among them. In a
# venv of its own: torch needs setuptools >= 77, with which colcon's build of the nodes' scripts
# gives them `#!python`.
COMPARE_VENV ?= .venv-compare
$(COMPARE_VENV)/.installed: setup.py setup.cfg
	test -x $(COMPARE_VENV)/bin/python || python3 -m venv $(COMPARE_VENV)
	$(COMPARE_VENV)/bin/python -m pip install --quiet --upgrade pip
	$(COMPARE_VENV)/bin/python -m pip install --quiet -e ".[compare]" pytest
	touch $@

compare: $(COMPARE_VENV)/.installed
	$(COMPARE_VENV)/bin/python -m pytest -q test/test_compare.py
	$(COMPARE_VENV)/bin/dual-learner compare --out docs/results/compare --jobs 2
	$(COMPARE_VENV)/bin/dual-learner report docs/REPORT.md

bench-graph: $(STAMP)
	$(PY) scripts/bench_graph.py

profile-graph: $(VENV)/.bench-installed
	$(PY) scripts/profile_graph.py
	$(PY) scripts/profile_graph.py --executor single

clean:
	rm -rf $(VENV) $(COMPARE_VENV) results build install log
