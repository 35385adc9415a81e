# cmaplib: the two commands that set everything up on a fresh machine.
#   make test       create .venv if needed, install, lint (ruff), run the test suite
#   make reproduce  create .venv if needed, install, run every notebook into results/

PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: all venv test test-fast lint bench reproduce clean

all: test

$(STAMP): requirements.txt pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet --no-compile -r requirements.txt
	$(BIN)/python -m pip install --quiet --no-deps -e .
	@# bytecode once, on every core: with PYTHONDONTWRITEBYTECODE set, each process (notebook kernels,
	@# sweep workers, the tests' subprocesses) would otherwise compile what it imports again (7 s -> 2 s);
	@# a file that does not compile only goes without bytecode
	$(BIN)/python -m compileall -q -j 0 $(VENV)/lib cmaplib > /dev/null || true
	touch $(STAMP)

venv: $(STAMP)

test: $(STAMP)
	$(BIN)/python -m ruff check cmaplib tests benchmarks
	$(BIN)/python -m pytest

lint: $(STAMP)
	$(BIN)/python -m ruff check cmaplib tests benchmarks

test-fast: $(STAMP)
	$(BIN)/python -m pytest -m "not slow"

bench: $(STAMP)
	$(BIN)/python benchmarks/run.py
	$(BIN)/python benchmarks/identify_bench.py
	$(BIN)/python benchmarks/simulate_bench.py

reproduce: $(STAMP)
	$(BIN)/python -m ipykernel install --sys-prefix --name cmaplib --display-name "Python (cmaplib)" > /dev/null
	CMAPLIB_BATCH=1 $(BIN)/python -m cmaplib.reproduce $(if $(QUICK),--quick)

clean:
	rm -rf $(VENV) build *.egg-info .pytest_cache
