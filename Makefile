# The README's two commands: `make run` and `make test`. Both create .venv on first use.
PYTHON ?= $(shell command -v python3.11 || command -v python3)
VENV := .venv
BIN := $(abspath $(VENV))/bin
STAMP := $(VENV)/.installed-stamp

.PHONY: run test test-fast lint dry-run clean

$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[dev]'
	touch $(STAMP)

## run the whole workflow on the configured dataset (default: the built-in demo world)
run: $(STAMP)
	PATH="$(BIN):$$PATH" $(BIN)/snakemake --cores all

# One pytest worker a core, and one more: the Slurm test's worker mostly waits for the
# cluster's status checks. tests/conftest.py groups the tests a module at a time and puts the
# modules with slow tests first; xdist would otherwise hand out the modules with the most tests
# first (--no-loadscope-reorder), which left the Slurm run alone at the end.
WORKERS := $(shell echo $$(( $$(nproc) + 1 )))
PYTEST := $(BIN)/pytest -n $(WORKERS) --dist loadgroup --no-loadscope-reorder

## the test suite, the slow end-to-end workflow test included
test: $(STAMP)
	PATH="$(BIN):$$PATH" $(PYTEST)

## the test suite without the slow end-to-end tests
test-fast: $(STAMP)
	PATH="$(BIN):$$PATH" $(PYTEST) -m "not slow"

lint: $(STAMP)
	$(BIN)/ruff check prosip tests benchmarks tools
	$(BIN)/ruff format --check prosip tests benchmarks tools
	$(BIN)/mypy
	$(BIN)/lint-imports
	PATH="$(BIN):$$PATH" $(BIN)/python tools/lint_workflow.py

dry-run: $(STAMP)
	PATH="$(BIN):$$PATH" $(BIN)/snakemake -n --cores all

clean:
	rm -rf results .snakemake
