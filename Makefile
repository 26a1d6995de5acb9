# pixelreach: `make install` then `make test`. `make help` lists everything.
PYTHON ?= python3
VENV   ?= .venv
BIN    := $(VENV)/bin
# The torch wheel installed before the package. torch==2.13.0 is a CPU build on this project's
# machines; elsewhere pick your own, e.g. `make install TORCH=torch`.
TORCH  ?= torch==2.13.0

.PHONY: help install test test-slow test-wheel package golden lint format docs tables docs-serve bench bench-learn study reproduce clean

help:  ## list the targets
	@grep -E '^[a-z-]+:.*## ' $(MAKEFILE_LIST) | awk -F':.*## ' '{printf "  make %-12s %s\n", $$1, $$2}'

install:  ## create .venv and install pixelreach (editable) with the dev tools
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet "$(TORCH)" || $(BIN)/pip install --quiet "torch>=2.2"
	$(BIN)/pip install --quiet -e ".[dev,docs]"

test:  ## the default test suite, one worker per core (a few minutes on 2 cores)
	$(BIN)/python -m pytest -q -n auto

test-slow:  ## the slow tests only: learning on the real arm, long CLI scenarios (CI runs them)
	$(BIN)/python -m pytest -q -n auto -m slow

test-wheel:  ## build the wheel, install it in a fresh venv, train/evaluate/study from elsewhere
	TORCH="$(TORCH)" $(BIN)/python -m pytest -q -m wheel tests/test_wheel.py

package:  ## build the sdist and wheel into dist/ and check their metadata (twine check)
	rm -rf dist
	$(BIN)/python -m build --outdir dist . > /dev/null
	$(BIN)/twine check --strict dist/*

# docsgen/ (the generators of this repository's pages) is not installed: python -m runs it from
# the repository root.
docs:  ## regenerate the config reference, check the tables, build the site strictly -> site/
	$(BIN)/python -m docsgen.config_reference docs/config-reference.md
	$(BIN)/python -m docsgen.tables --check
	NO_MKDOCS_2_WARNING=1 $(BIN)/mkdocs build --strict

tables:  ## re-render every results table of README.md and docs/ from docs/data
	$(BIN)/python -m docsgen.tables

docs-serve:  ## serve the site with live reload on http://127.0.0.1:8000
	$(BIN)/mkdocs serve

golden:  ## record this machine's golden digests from the reference commit (tests/golden/sets.json)
	$(BIN)/python -m tests.golden.record

lint:  ## ruff check and format check
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .

format:  ## apply ruff's fixes and formatting
	$(BIN)/ruff check --fix .
	$(BIN)/ruff format .

bench:  ## env and render speed, every robot side by side -> outputs/bench/{env,robots}.json
	$(BIN)/pixelreach-bench env
	$(BIN)/pixelreach-bench robots

bench-learn:  ## 5 seeds x both objectives -> outputs/bench/learn.json
	$(BIN)/pixelreach-bench learn

study:  ## summarise the newest sweep under outputs/multirun (or SWEEP=dir)
	$(BIN)/pixelreach-study $(or $(SWEEP),latest)

reproduce:  ## the report's sessions, lr study and original agent -> docs/reproduction.md (~10 min)
	$(BIN)/pixelreach-reproduce --out outputs/reproduce
	$(BIN)/python -m docsgen.reproduction outputs/reproduce

clean:  ## remove caches (keeps outputs/)
	rm -rf .pytest_cache .ruff_cache build *.egg-info
