# Set-up, tests, the main job and the benchmarks, all from the project's own files.
#   make run        create the venv if needed, install everything, run the main job
#   make test       the full test suite (what CI runs)
#   make test-fast  the suite without the tests marked slow
#   make bench      every benchmarks/*.py script (installs requirements-bench.txt first)
#   make clean      remove the venv and build artifacts

VENV ?= .venv
# The ROS wheels are built for CPython 3.11: prefer it when several interpreters exist.
PYTHON ?= $(shell command -v python3.11 2>/dev/null || echo python3)
PYTEST_ARGS ?=
ARGS ?=

VENV_DIR := $(abspath $(VENV))
BIN := $(VENV_DIR)/bin
REQUIREMENTS_STAMP := $(VENV_DIR)/.cpg_walker-requirements.stamp
INSTALL_STAMP := $(VENV_DIR)/.cpg_walker-install.stamp

# A venv's interpreter re-executes itself once with the ROS library path of that venv; values
# inherited from another venv's process would make it skip that step and load the wrong
# libraries.
unexport _ROS_WHEELS_BOOTSTRAP_COMPLETE
unexport LD_LIBRARY_PATH

# Everything the installed package is made of; a change to any of it reinstalls.
PACKAGE_FILES := setup.py setup.cfg package.xml resource/cpg_walker $(wildcard shims/*) \
	$(shell find walker_sim cpg_controller gait_supervisor cpg_walker -name '*.py' \
		-not -path '*/__pycache__/*' 2>/dev/null) \
	$(shell find config -name '*.yaml' 2>/dev/null) \
	$(wildcard launch/*.launch.py) \
	$(shell find reference -maxdepth 1 -type f -not -name '.*' 2>/dev/null)

.PHONY: venv test test-fast run bench clean clean-cache

venv: $(INSTALL_STAMP)

$(BIN)/python:
	$(PYTHON) -m venv $(VENV_DIR)
	$(BIN)/python -m pip install --quiet --upgrade pip

$(REQUIREMENTS_STAMP): requirements.txt requirements-dev.txt | $(BIN)/python
	$(BIN)/python -m pip install --quiet -r requirements.txt -r requirements-dev.txt
	touch $@

# Non-editable, so that the ament index marker and the lib/cpg_walker shims are installed;
# setuptools' stale build/lib would otherwise bring deleted modules back into the wheel.
$(INSTALL_STAMP): $(REQUIREMENTS_STAMP) $(PACKAGE_FILES)
	rm -rf build/lib build/bdist.* cpg_walker.egg-info
	$(BIN)/python -m pip install --quiet --no-deps --force-reinstall .
	touch $@

test: $(INSTALL_STAMP)
	AMENT_PREFIX_PATH=$(VENV_DIR) $(BIN)/python -m pytest test -q $(PYTEST_ARGS)

test-fast: $(INSTALL_STAMP)
	AMENT_PREFIX_PATH=$(VENV_DIR) $(BIN)/python -m pytest test -q -m 'not slow' $(PYTEST_ARGS)

run: $(INSTALL_STAMP)
	AMENT_PREFIX_PATH=$(VENV_DIR)$(if $(AMENT_PREFIX_PATH),:$(AMENT_PREFIX_PATH)) \
		$(BIN)/cpg-walker run $(ARGS)

BENCH_STAMP := $(VENV_DIR)/.cpg_walker-bench.stamp

# The benchmark-only extra (mujoco), installed for `make bench` only.
$(BENCH_STAMP): requirements-bench.txt | $(BIN)/python
	$(BIN)/python -m pip install --quiet -r requirements-bench.txt
	touch $@

bench: $(INSTALL_STAMP) $(BENCH_STAMP)
	@set -e; scripts="$$(ls benchmarks/*.py 2>/dev/null || true)"; \
	if [ -z "$$scripts" ]; then echo 'make bench: no benchmarks/*.py scripts' >&2; exit 1; fi; \
	for script in $$scripts; do \
		echo "== $$script"; \
		AMENT_PREFIX_PATH=$(VENV_DIR) $(BIN)/python "$$script"; \
	done

clean-cache:
	find . -path './.git' -prune -o -path '*/site-packages' -prune -o \( -name '*.nbi' -o -name '*.nbc' \) -type f -print -exec rm -f {} +

clean:
	rm -rf $(VENV_DIR) build/lib build/bdist.* cpg_walker.egg-info .pytest_cache
	find . -name __pycache__ -type d -not -path './.git/*' -prune -exec rm -rf {} +
