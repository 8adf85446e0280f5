# likeme: two commands on a fresh machine.
#   make demo   the whole story on the embedded simulator
#   make test   the test suite (and ruff)
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP_RUN  := $(VENV)/.installed-run
STAMP_TEST := $(VENV)/.installed-test
export MUJOCO_GL ?= egl

.PHONY: demo test lint bench clean

$(PY):
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip

$(STAMP_RUN): pyproject.toml | $(PY)
	$(PY) -m pip install --quiet -e .
	touch $@

$(STAMP_TEST): pyproject.toml | $(PY)
	$(PY) -m pip install --quiet -e '.[test,bench]'
	touch $@ $(STAMP_RUN)

demo: $(STAMP_RUN)
	$(VENV)/bin/likeme demo --out likeme-report

test: $(STAMP_TEST)
	$(VENV)/bin/ruff check likeme tests benchmarks examples
	$(PY) -m pytest

bench: $(STAMP_TEST)
	$(PY) benchmarks/inference.py
	$(PY) benchmarks/perception.py
	$(PY) benchmarks/world.py
	$(PY) benchmarks/calibration.py
	$(PY) benchmarks/executors.py

clean:
	rm -rf $(VENV) likeme-report .pytest_cache .hypothesis
