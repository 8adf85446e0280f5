# likeme: two commands on a fresh machine.
#   make demo   the whole story on the embedded simulator
#   make test   ruff, mypy and the whole test suite (two workers)
#   make check  ruff, mypy and the quick tests (not marked slow): the lane to run often
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP_RUN  := $(VENV)/.installed-run
STAMP_TEST := $(VENV)/.installed-test
INTEROP := .venv-interop
LEROBOT ?= lerobot==0.4.4
export MUJOCO_GL ?= egl

.PHONY: demo test check lint types bench clean interop docs serve-docs

$(PY):
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip

$(STAMP_RUN): pyproject.toml | $(PY)
	$(PY) -m pip install --quiet -e '.[sim]'
	touch $@

$(STAMP_TEST): pyproject.toml | $(PY)
	$(PY) -m pip install --quiet -e '.[test,bench]'
	touch $@ $(STAMP_RUN)

demo: $(STAMP_RUN)
	$(VENV)/bin/likeme demo --out likeme-report

lint: $(STAMP_TEST)
	$(VENV)/bin/ruff check likeme tests benchmarks examples docs

types: $(STAMP_TEST)
	$(VENV)/bin/mypy

# The suite writes byte-code caches even where PYTHONDONTWRITEBYTECODE is set (an empty
# value is unset): an editable install has none, and the ~200 CLI processes and workers
# the tests start would each compile likeme again (about 0.15 s CPU each), and pytest
# would rewrite every test module in each worker. BLAS runs one thread a process: the
# two test workers already fill the two cores, and OpenBLAS's extra threads only spin.
TESTENV := PYTHONDONTWRITEBYTECODE= OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1

test: lint types
	$(TESTENV) $(PY) -m pytest -n 2 --dist loadfile

check: lint types
	$(TESTENV) $(PY) -m pytest -n 2 --dist loadfile -m "not slow"

bench: $(STAMP_TEST)
	$(PY) benchmarks/inference.py
	$(PY) benchmarks/perception.py
	$(PY) benchmarks/world.py
	$(PY) benchmarks/calibration.py
	$(PY) benchmarks/formats.py
	$(PY) benchmarks/learn_memory.py --quick
	$(PY) benchmarks/executors.py

# The documentation site: site/ (mkdocs build --strict; make test builds it too).
docs: $(STAMP_TEST)
	$(VENV)/bin/mkdocs build --strict

serve-docs: $(STAMP_TEST)
	$(VENV)/bin/mkdocs serve

# LeRobot reads likeme's LeRobot exports: lerobot (with torch) in its own environment.
interop: $(STAMP_TEST)
	test -x $(INTEROP)/bin/python || $(PYTHON) -m venv $(INTEROP)
	$(INTEROP)/bin/pip install --quiet '$(LEROBOT)'
	rm -rf interop-out
	$(PY) examples/interop/lerobot_sources.py interop-out
	$(VENV)/bin/likeme export-lerobot interop-out/demo-push interop-out/demo-place -o interop-out/lerobot-demos
	$(VENV)/bin/likeme export-lerobot interop-out/demo-push --images -o interop-out/lerobot-images
	$(VENV)/bin/likeme export-lerobot interop-out/explore.jsonl -o interop-out/lerobot-trials
	HF_HUB_OFFLINE=1 $(INTEROP)/bin/python examples/interop/lerobot_load.py interop-out/lerobot-demos interop-out/lerobot-images interop-out/lerobot-trials

clean:
	rm -rf $(VENV) $(INTEROP) interop-out likeme-report site .pytest_cache .hypothesis
