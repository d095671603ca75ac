# The two set-up commands: `make demo` and `make test` create .venv and install everything.
VENV ?= .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed
export NUMBA_CACHE_DIR ?= $(CURDIR)/.numba_cache

.PHONY: demo test figures bench report clean

$(STAMP): setup.py setup.cfg package.xml
	test -x $(PY) || python3 -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e ".[ros,test]"
	touch $(STAMP)

demo: $(STAMP)
	$(VENV)/bin/dual-learner demo --out results/demo

figures: $(STAMP)
	$(VENV)/bin/dual-learner demo --out results/demo

test: $(STAMP)
	rm -rf $(NUMBA_CACHE_DIR)
	$(PY) -m pytest -q test

bench: $(STAMP)
	$(PY) scripts/bench_engine.py

clean:
	rm -rf $(VENV) .numba_cache results build install log
