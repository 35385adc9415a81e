# cmaplib: the two commands that set everything up on a fresh machine.
#   make test       create .venv if needed, install, lint (ruff), run the test suite
#   make reproduce  create .venv if needed, install, run every notebook into results/ and build the report
#   make docs       rebuild the report (results/report/) from the executed notebooks and tables in results/
#   make lock       pin requirements.txt's ranges again into requirements-lock.txt (UPGRADE=1: the newest releases)
# Both install the exact versions of requirements-lock.txt (docs/decisions.md, "The exact versions").

PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed
LOCK := requirements-lock.txt

.PHONY: all venv test test-fast lint bench reproduce docs lock clean

all: test

$(STAMP): $(LOCK) pyproject.toml setup.py
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	@# uv installs the wheels in parallel (about 11 s from a cold cache, against about 50 s for pip); pip when uv cannot be had
	($(BIN)/python -m pip install --quiet uv && $(BIN)/uv pip install --python $(BIN)/python --quiet \
	   -r $(LOCK) -e . ) \
	|| ($(BIN)/python -m pip install --quiet --upgrade pip \
	    && $(BIN)/python -m pip install --quiet --no-compile -r $(LOCK) \
	    && $(BIN)/python -m pip install --quiet --no-deps -e .)
	@# the notebooks' kernel, inside .venv: papermill -k cmaplib works after make test as after make reproduce
	$(BIN)/python -m ipykernel install --sys-prefix --name cmaplib --display-name "Python (cmaplib)" > /dev/null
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
	CMAPLIB_BATCH=1 $(BIN)/python -m cmaplib.replication.reproduce $(if $(QUICK),--quick)

docs: $(STAMP)
	$(BIN)/python -m cmaplib.replication.report results

# the ranges of requirements.txt resolved for any Python 3.11 on this platform; the pins that still fit are kept
lock:
	test -x $(BIN)/uv || ((test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)) && $(BIN)/python -m pip install --quiet uv)
	$(BIN)/uv pip compile requirements.txt --python-version 3.11 $(if $(UPGRADE),--upgrade) --quiet \
	  --no-emit-index-url --no-emit-find-links --custom-compile-command "make lock" -o $(LOCK)

clean:
	rm -rf $(VENV) build *.egg-info .pytest_cache
