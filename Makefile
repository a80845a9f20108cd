# `make demo` and `make test` do all set-up themselves (a virtual environment in .venv). The demo needs
# only the package and its runtime dependencies; the tests add the [dev] extra (torch, SB3, Ray, linters).
VENV ?= .venv
BIN := $(VENV)/bin
RUNTIME := $(VENV)/.installed
STAMP := $(VENV)/.installed-dev

.PHONY: demo test lint bench clean rllib

$(BIN)/python:
	python3 -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip

$(RUNTIME): pyproject.toml | $(BIN)/python
	$(BIN)/python -m pip install --quiet -e .
	touch $@

$(STAMP): pyproject.toml | $(BIN)/python
	$(BIN)/python -m pip install --quiet -e '.[dev]'
	touch $(RUNTIME) $@

# RLlib in an environment of its own: ray[rllib] 2.61.0 requires gymnasium==1.2.2 (this package takes
# gymnasium>=1.0; the main environment resolves 1.4). `make rllib` builds it and runs the RLlib recipe's test,
# which must run there, not skip (AEMADM_REQUIRE_RLLIB=1); .ci/run calls it after `make test`.
RLLIB_VENV := .venv-rllib
# .deps touches nothing in the source tree (the editable install writes its egg-info here), so .ci/run
# builds it while the main environment installs
$(RLLIB_VENV)/.deps:
	python3 -m venv $(RLLIB_VENV)
	$(RLLIB_VENV)/bin/python -m pip install --quiet torch==2.13.0 pytest 'ray[rllib]==2.61.0'
	touch $@

$(RLLIB_VENV)/.installed: pyproject.toml $(RLLIB_VENV)/.deps
	$(RLLIB_VENV)/bin/python -m pip install --quiet -e .
	touch $@

rllib: $(RLLIB_VENV)/.installed
	SDL_VIDEODRIVER=dummy AEMADM_REQUIRE_RLLIB=1 $(RLLIB_VENV)/bin/python -m pytest -q -p no:cacheprovider \
		tests/test_examples.py -k rllib

DEMO_DB ?= results/demo.sqlite

# A quick tournament: AE-MADM, AE and MADM against the paper's epsilon-greedy, epsilon-decreasing and
# softmax robots, 1 v 1, 10 rounds a match, 2 seeds; resumable (rerun it and nothing is replayed).
demo: $(RUNTIME)
	$(BIN)/aemadm-arena tournament --entrants ae-madm,ae,madm \
		--opponents epsilon-greedy,epsilon-decreasing,softmax --rounds 10 --seeds 2 --workers 2 --db $(DEMO_DB)

# one pytest worker per core (pytest-xdist): the suite is CPU-bound and its tests are independent
test: $(STAMP)
	SDL_VIDEODRIVER=dummy $(BIN)/python -m pytest -n auto --durations=25

lint: $(STAMP)
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .
	$(BIN)/lint-imports
	$(BIN)/mypy

bench: $(STAMP)
	$(BIN)/python benchmarks/bench_core.py --out docs/benchmarks/core.json
	SDL_VIDEODRIVER=dummy $(BIN)/python benchmarks/bench_tank_arena.py --out docs/benchmarks/tank_arena.json
	$(BIN)/python benchmarks/bench_wmr.py --out docs/benchmarks/wmr.json
	SDL_VIDEODRIVER=dummy $(BIN)/python benchmarks/bench_tournament.py --out docs/benchmarks/tournament.json
	$(BIN)/python benchmarks/bench_speed.py --out docs/benchmarks/speed.json --profile docs/benchmarks/speed_profile.txt
	$(BIN)/python benchmarks/bench_leaderboard.py --out docs/benchmarks/leaderboard.json

clean:
	rm -rf $(VENV) results .pytest_cache .hypothesis
