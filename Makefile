# evosub — the commands a new user needs. `make run` and `make test` do all the set-up.
PY      ?= python3
VENV    := .venv
BIN     := $(VENV)/bin
STAMP   := $(VENV)/.installed

# Compiled bytecode kept in the venv even where the environment sets PYTHONDONTWRITEBYTECODE
# (an empty value unsets it): the test suite starts the CLI in hundreds of subprocesses, and
# each would otherwise compile the editable install's sources again (about a quarter of their
# CPU time). The cache lives in .venv, so the source tree stays clean.
export PYTHONDONTWRITEBYTECODE :=
export PYTHONPYCACHEPREFIX := $(CURDIR)/$(VENV)/pycache

.PHONY: install run test readme bench reference lint clean

$(BIN)/python:
	$(PY) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip

$(STAMP): $(BIN)/python pyproject.toml
	$(BIN)/pip install --quiet -e '.[dev]'
	touch $(STAMP)

install: $(STAMP)

# Evolve the evolution-and-learning chapter's recharge architecture (stage 1, R1) on a small budget (half the
# seed's generations; under a minute here on the kinematic engine), then replay the champion
# in pybullet and draw its graph.
run: install
	$(BIN)/evosub evolve experiments/recharge.yaml --out runs/default --force \
		--generations 10 --workers 2
	$(BIN)/evosub replay runs/default --gif
	$(BIN)/evosub graph runs/default
	@echo "run folder runs/default: metrics.csv, fitness.png, champion.json, checkpoints/;"
	@echo "champion replay in runs/default/replay/ (trajectory.png, activity.png, episode.gif)"

test: install
	$(BIN)/python -m pytest -q -n 2

# Every command of the README, in order, in a fresh folder, on a smoke-test budget
# (EVOSUB_SMOKE=1; tests/test_readme.py).
readme: install
	$(BIN)/python -m pytest -q -m slow tests/test_readme.py

bench: install
	$(BIN)/python benchmarks/bench.py
	$(BIN)/python benchmarks/kinematic.py
	$(BIN)/python benchmarks/evolve_engines.py recharge esp_avoid ctrnn_line
	$(BIN)/python benchmarks/workers.py recharge ctrnn_tmaze

reference: install
	$(BIN)/python -m pytest -q -m slow tests/reference -s

lint: install
	$(BIN)/ruff check .
	$(BIN)/mypy evosub behaviours arbitration genomes evolution robots worlds accel

clean:
	rm -rf $(VENV) runs build *.egg-info .pytest_cache
