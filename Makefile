# `make demo` and `make test` do all set-up themselves (a virtual environment in .venv), from the lock
# requirements/dev.txt: the demo takes the package's runtime dependencies at the locked versions, the tests the
# whole locked environment (the [dev] extra: torch, SB3, Ray, ...; pytest and its plugins; the linters).
# `make lint` has an environment of its own with the linters and the package's runtime dependencies only.
# `make lock` refreshes the lock on purpose; `make test-latest` runs the suite on the newest allowed versions.
VENV ?= .venv
BIN := $(VENV)/bin
RUNTIME := $(VENV)/.installed
STAMP := $(VENV)/.installed-dev
LOCK := requirements/dev.txt

.PHONY: demo test test-latest lint lock lock-upgrade docs bench clean rllib

$(BIN)/python:
	python3 -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip

$(RUNTIME): pyproject.toml $(LOCK) | $(BIN)/python
	$(BIN)/python -m pip install --quiet -c $(LOCK) -e .
	touch $@

# exactly the lock (pip-sync's effect with plain pip: what the lock names, at its versions), then the package
$(STAMP): pyproject.toml $(LOCK) | $(BIN)/python
	$(BIN)/python -m pip install --quiet -r $(LOCK)
	$(BIN)/python -m pip install --quiet --no-deps -e .
	touch $(RUNTIME) $@

# The linters judge the code with the package's runtime dependencies installed (mypy reads their types), at
# the lock's versions; nothing of [dev] (torch, Ray, ...), so a fresh clone lints in about a minute.
LINT_VENV := .venv-lint
$(LINT_VENV)/.installed: pyproject.toml $(LOCK) requirements/lint.in
	python3 -m venv $(LINT_VENV)
	$(LINT_VENV)/bin/python -m pip install --quiet --upgrade pip
	$(LINT_VENV)/bin/python -m pip install --quiet -c $(LOCK) -r requirements/lint.in -e .
	touch $@

lint: $(LINT_VENV)/.installed
	$(LINT_VENV)/bin/ruff check .
	$(LINT_VENV)/bin/ruff format --check .
	$(LINT_VENV)/bin/lint-imports
	$(LINT_VENV)/bin/mypy

# The lock. `make lock` brings it in line with pyproject.toml and requirements/*.in (a new or changed requirement),
# keeping every other pin; `make lock-upgrade` refreshes it on purpose: the newest versions the ranges and pins
# allow. Both resolve with pip-tools (itself pinned). Review the diff, run `make lint test`, commit it with the
# reason for what it bumps.
PIP_TOOLS := pip-tools==7.7.0
LOCK_VENV := .venv-lock
LOCK_INPUTS := pyproject.toml requirements/lint.in requirements/test.in requirements/docs.in
COMPILE = CUSTOM_COMPILE_COMMAND="make lock" $(LOCK_VENV)/bin/pip-compile --quiet --extra dev --strip-extras \
	--allow-unsafe --no-emit-index-url --no-emit-find-links --output-file $(LOCK)
$(LOCK_VENV)/bin/pip-compile:
	python3 -m venv $(LOCK_VENV)
	$(LOCK_VENV)/bin/python -m pip install --quiet --upgrade pip $(PIP_TOOLS)

lock: $(LOCK_VENV)/bin/pip-compile
	$(COMPILE) $(LOCK_INPUTS)

lock-upgrade: $(LOCK_VENV)/bin/pip-compile
	$(COMPILE) --upgrade $(LOCK_INPUTS)

# The suite on the newest versions the ranges allow (no lock; the judges keep their pins): what `make lock`
# would bring, tried before it is taken. Its own environment, so .venv stays on the lock.
LATEST_VENV := .venv-latest
test-latest:
	rm -rf $(LATEST_VENV)
	python3 -m venv $(LATEST_VENV)
	$(LATEST_VENV)/bin/python -m pip install --quiet --upgrade pip
	$(LATEST_VENV)/bin/python -m pip install --quiet --upgrade --upgrade-strategy eager -r requirements/test.in -e '.[dev]'
	SDL_VIDEODRIVER=dummy $(LATEST_VENV)/bin/python -m pytest -n auto -p no:cacheprovider

# RLlib in an environment of its own: ray[rllib] 2.61.0 requires gymnasium==1.2.2 (this package takes
# gymnasium>=1.0; the main environment resolves 1.4). `make rllib` builds it and runs the RLlib recipe's test,
# which must run there, not skip (AEMADM_REQUIRE_RLLIB=1); .ci/run calls it after `make test`.
RLLIB_VENV := .venv-rllib
# .deps touches nothing in the source tree (the editable install writes its egg-info here), so .ci/run
# builds it while the main environment installs
$(RLLIB_VENV)/.deps:
	python3 -m venv $(RLLIB_VENV)
	$(RLLIB_VENV)/bin/python -m pip install --quiet -c requirements/test.in torch==2.13.0 pytest 'ray[rllib]==2.61.0'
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

# The documentation site, built offline into site/ in strict mode (a warning, a broken link or anchor, is an
# error). Its generated pages are committed; the tests fail when one is stale.
docs: $(STAMP)
	NO_MKDOCS_2_WARNING=1 $(BIN)/mkdocs build --strict --quiet --site-dir site
	@echo "the site: site/index.html (it opens from file://; for its search, serve it: .venv/bin/mkdocs serve)"

bench: $(STAMP)
	$(BIN)/python benchmarks/bench_core.py --out docs/benchmarks/core.json
	SDL_VIDEODRIVER=dummy $(BIN)/python benchmarks/bench_tank_arena.py --out docs/benchmarks/tank_arena.json
	$(BIN)/python benchmarks/bench_wmr.py --out docs/benchmarks/wmr.json
	SDL_VIDEODRIVER=dummy $(BIN)/python benchmarks/bench_tournament.py --out docs/benchmarks/tournament.json
	$(BIN)/python benchmarks/bench_speed.py --out docs/benchmarks/speed.json --profile docs/benchmarks/speed_profile.txt
	$(BIN)/python benchmarks/bench_leaderboard.py --out docs/benchmarks/leaderboard.json

clean:
	rm -rf $(VENV) $(LINT_VENV) $(LOCK_VENV) $(LATEST_VENV) results site .pytest_cache .hypothesis
