# adaptive_gripper: one-command set-up, demo and test. See README.md.
#
#   make demo    set up (if needed) and run the demo
#   make test    set up (if needed), run the whole test suite and its lint checks
#   make packaging-check  both packages built with colcon and the interfaces by an isolated pip
#                build (CI runs it after make test)
#   make test-py312  the same set-up in .venv312 under Python 3.12 (Ubuntu 24.04's, what apt users
#                of Jazzy have), then the tests that are not marked slow: the quick core and the
#                ROS tests across processes (CI runs it after make test)
#
# `make setup` is idempotent: each step runs again only when its inputs changed.

PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
PIP := $(PY) -m pip --disable-pip-version-check
# The venv's bin first: CMake finds the ROS wheels' CMake packages through it.
export PATH := $(CURDIR)/$(VENV)/bin:$(PATH)

STAMP_DEPS := $(VENV)/.stamp-deps
STAMP_IFACES := $(VENV)/.stamp-interfaces
STAMP_PKG := $(VENV)/.stamp-package
IFACE_SRC := $(shell find adaptive_gripper_interfaces -type f \( -name '*.msg' -o -name '*.srv' \
	-o -name '*.action' -o -name '*.txt' -o -name '*.xml' -o -name '*.toml' -o -name '*.cmake' \))

# The suite on the machine's cores, at most two (pytest-xdist), each test file in one worker (its
# module fixtures, such as a shared bring-up, start once); each worker has its own ROS domains.
# `make test PYTEST_ARGS=` runs it in one process.
PYTEST_ARGS ?= -n auto --maxprocesses=2 --dist loadfile

# Python 3.12: python3.12 on PATH if it runs, else pyenv's 3.12.
VENV312 := .venv312
PYTHON312 ?= $(shell for p in python3.12 $$(ls -d $${PYENV_ROOT:-$$HOME/.pyenv}/versions/3.12*/bin/python3.12 2>/dev/null); do $$p -c '' 2>/dev/null && { echo $$p; break; }; done)

.PHONY: setup demo test test-py312 lint packaging-check colcon-check pip-build-check bench pictures parameters constraints clean

setup: $(STAMP_PKG)

$(PY):
	$(PYTHON) -m venv $(VENV)

$(STAMP_DEPS): constraints.txt requirements-dev.txt | $(PY)
	$(PIP) install -q pip==26.3
	$(PIP) install -q -c constraints.txt -r requirements-dev.txt
	touch $@

$(STAMP_IFACES): $(STAMP_DEPS) $(IFACE_SRC)
	$(PIP) install -q --no-build-isolation --no-deps --force-reinstall ./adaptive_gripper_interfaces
	$(PY) -c 'import adaptive_gripper_interfaces.action, adaptive_gripper_interfaces.msg, adaptive_gripper_interfaces.srv'
	touch $@

$(STAMP_PKG): $(STAMP_IFACES) setup.py setup.cfg package.xml
	$(PIP) install -q --no-build-isolation --no-deps -e .
	touch $@

demo: setup
	$(VENV)/bin/adaptive-gripper demo

test: setup
	$(PY) -m pytest $(PYTEST_ARGS)

# The builds a user of colcon and a user of pip make, from clean copies (about 2 minutes).
packaging-check: colcon-check pip-build-check

test-py312:
	@test -n "$(PYTHON312)" || { echo 'make test-py312: no python3.12 found (Ubuntu 24.04: apt install python3.12-venv; elsewhere: pyenv install 3.12)'; exit 1; }
	$(MAKE) --no-print-directory setup VENV=$(VENV312) PYTHON=$(PYTHON312)
	$(VENV312)/bin/python -m pytest -m 'not slow' $(PYTEST_ARGS)

lint: setup
	$(PY) -m pytest test/test_lint.py

# Both packages built with colcon from a clean copy of the tree (git's tracked files).
colcon-check: setup
	scripts/colcon_check.sh

# The interfaces built the way a pip-only user builds them: isolated, in a clean environment.
pip-build-check: setup
	scripts/pip_build_check.sh

# Every picture of docs/ and docs/pictures.json (the sweeps resume their CSVs in docs/sim).
pictures: setup
	$(PY) bench/pictures.py

# config/<node>.yaml and the parameter tables of docs/CONTRACT.md, from the nodes' tables
parameters: setup
	$(PY) -m adaptive_gripper.nodes.parameter_files

bench: setup
	for b in bench/bench_*.py; do echo "== $$b"; $(PY) $$b || exit 1; done

# Re-pin every package after changing requirements-dev.txt.
constraints: $(PY)
	$(PIP) install -q -r requirements-dev.txt
	(echo '# Exact versions for make setup (pip freeze of a working .venv). Regenerate: make constraints'; \
	 $(PIP) freeze --all --exclude-editable | grep -viE '^adaptive[-_]gripper') > constraints.txt

clean:
	rm -rf $(VENV) $(VENV312) build install log .pytest_cache
