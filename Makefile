# cmaplib: the two commands that set everything up on a fresh machine.
#   make test       create .venv if needed, install, lint (ruff), run the test suite
#   make reproduce  create .venv if needed, install, run every notebook into results/ and build the report
#   make docs       rebuild the report (results/report/) from the executed notebooks and tables in results/

PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

.PHONY: all venv test test-fast lint bench reproduce docs clean

all: test

$(STAMP): requirements.txt pyproject.toml setup.py
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	@# uv installs the wheels in parallel (about 11 s from a cold cache, against about 50 s for pip); pip when uv cannot be had
	($(BIN)/python -m pip install --quiet uv && $(BIN)/uv pip install --python $(BIN)/python --quiet \
	   -r requirements.txt -e . ) \
	|| ($(BIN)/python -m pip install --quiet --upgrade pip \
	    && $(BIN)/python -m pip install --quiet --no-compile -r requirements.txt \
	    && $(BIN)/python -m pip install --quiet --no-deps -e .)
	@# bytecode of what the processes import, once (tools/write_bytecode.py: 1-2 s less for each process)
	env -u PYTHONDONTWRITEBYTECODE $(BIN)/python tools/write_bytecode.py
	touch $(STAMP)

venv: $(STAMP)

test: $(STAMP)
	$(BIN)/python -m ruff check cmaplib tests benchmarks tools
	$(BIN)/python -m pytest

lint: $(STAMP)
	$(BIN)/python -m ruff check cmaplib tests benchmarks tools

test-fast: $(STAMP)
	$(BIN)/python -m pytest -m "not slow"

bench: $(STAMP)
	$(BIN)/python benchmarks/run.py
	$(BIN)/python benchmarks/identify_bench.py
	$(BIN)/python benchmarks/simulate_bench.py

reproduce: $(STAMP)
	$(BIN)/python -m ipykernel install --sys-prefix --name cmaplib --display-name "Python (cmaplib)" > /dev/null
	CMAPLIB_BATCH=1 $(BIN)/python -m cmaplib.replication.reproduce $(if $(QUICK),--quick)

docs: $(STAMP)
	$(BIN)/python -m cmaplib.replication.report results

clean:
	rm -rf $(VENV) build *.egg-info .pytest_cache
