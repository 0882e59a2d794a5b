# Two commands do all the set-up: `make demo` and `make test`. Both build .venv from the committed
# lock (requirements.lock), so a fresh clone gets exactly the tested versions on any day.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
LOCK := requirements.lock
# The venv is rebuilt from scratch when the lock changes (so nothing outside the lock survives),
# and pegbt alone is reinstalled when pyproject.toml changes (entry points, package data).
LOCKED := $(VENV)/.locked
STAMP := $(VENV)/.pegbt-installed
# The newest versions pyproject.toml allows, in a venv of their own (make test-latest)
LATEST := .venv-latest
# Where the CPU build of torch comes from when the lock is refreshed: this machine keeps the
# wheel on disk; elsewhere give https://download.pytorch.org/whl/cpu/torch/ (docs/getting-started/environment.md).
TORCH_WHEELS ?= /opt/wheels
PIP := --quiet --disable-pip-version-check
# headless rendering (software Mesa where there is no GPU)
export MUJOCO_GL ?= egl

.PHONY: demo test check lint typecheck docs lock test-latest btcpp-golden

$(LOCKED): $(LOCK)
	rm -rf $(VENV)
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install $(PIP) --require-hashes -r $(LOCK)
	@touch $@

$(STAMP): $(LOCKED) pyproject.toml
	$(BIN)/python -m pip install $(PIP) --no-deps --no-build-isolation -e .
	@touch $@

demo: $(STAMP)
	$(BIN)/pegbt run trees/round_hole_insertion.yaml --episodes 10 --workers 2

# The report's browser test needs Chromium: installed here when it can be (apt-get, as root), never
# failing the target; without it that one test is skipped and says why.
test: $(STAMP)
	@command -v chromium >/dev/null || { [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null && \
		echo "installing chromium for the report's browser test" && \
		DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null 2>&1; } || true
	$(BIN)/python -m pytest -q

lint: $(STAMP)
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .

typecheck: $(STAMP)
	$(BIN)/mypy

# The documentation site into site/: docs/ and the pages tools/docs_pages.py generates from the
# code and benchmarks/results/ (an MkDocs hook); --strict: a broken link or a missing page fails.
docs: $(STAMP)
	NO_MKDOCS_2_WARNING=1 $(BIN)/mkdocs build --strict --quiet

# what CI runs before the tests, in its order (pre-commit runs the same)
check: lint typecheck

# Refresh the lock to the newest versions pyproject.toml allows, for this machine's Python; then
# `make test`, rerun the benchmarks and update the figures they quote (docs/getting-started/environment.md).
lock: $(STAMP)
	$(BIN)/uv pip compile --quiet pyproject.toml --extra dev --generate-hashes --upgrade \
		--python-version 3.11 --find-links $(TORCH_WHEELS) --no-emit-find-links \
		--custom-compile-command "make lock" -o $(LOCK)

# The suite on the newest allowed versions, beside the locked venv: drift shows here first.
test-latest:
	rm -rf $(LATEST)
	$(PYTHON) -m venv $(LATEST)
	$(LATEST)/bin/python -m pip install $(PIP) --upgrade --upgrade-strategy eager -e '.[dev]'
	@$(LATEST)/bin/python -m pip list --format=freeze | grep -iE '^(mujoco|numpy|torch|py[-_]trees)=='
	$(LATEST)/bin/python -m pytest -q

# The BehaviorTree.CPP goldens (docs/guide/btcpp.md): build BT.CPP 4.10.0 from the source tree you
# give and the reference runner against it, then run the corpus and the shipped trees in it and
# write tests/btcpp_corpus/golden.json, which `make test` holds pegbt to. BTCPP_INSTALL=PREFIX
# reuses an installed BT.CPP instead of building it.
BTCPP_BUILD ?= build/btcpp
btcpp-golden: $(STAMP)
	@test -n "$(BTCPP_SRC)" || { echo "usage: make btcpp-golden BTCPP_SRC=<BehaviorTree.CPP 4.10.0 source tree>"; exit 2; }
	tools/btcpp/build_btcpp.sh "$(BTCPP_SRC)" "$(BTCPP_BUILD)"
	$(BIN)/python tools/btcpp/reference.py --runner "$(BTCPP_BUILD)/runner/pegbt_btcpp_runner" \
		--commit "$$(cat "$(BTCPP_BUILD)/commit")" --show
