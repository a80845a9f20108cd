# `make demo` and `make test` do all set-up themselves (a virtual environment in .venv).
VENV ?= .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed-dev

.PHONY: demo test lint bench clean

$(STAMP): pyproject.toml
	python3 -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[dev]'
	touch $@

demo: $(STAMP)
	$(BIN)/aemadm-arena reproduce migration --quick

test: $(STAMP)
	SDL_VIDEODRIVER=dummy $(BIN)/python -m pytest

lint: $(STAMP)
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .
	$(BIN)/lint-imports
	$(BIN)/mypy

bench: $(STAMP)
	$(BIN)/python benchmarks/bench_core.py --out docs/benchmarks/core.json
	SDL_VIDEODRIVER=dummy $(BIN)/python benchmarks/bench_tank_arena.py --out docs/benchmarks/tank_arena.json
	$(BIN)/python benchmarks/bench_wmr.py --out docs/benchmarks/wmr.json

clean:
	rm -rf $(VENV) results .pytest_cache .hypothesis
