# Two entry points that work on a fresh machine: `make validate` and `make test`.
# Each creates the virtual environment .venv on first use, with $(PYTHON) (3.11 to 3.13).
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
export MUJOCO_GL ?= disable

# Empty if $(PYTHON) can make the venv, else the one line that says why not (checked only
# when .venv is to be made, before anything is created).
PYTHON_VERSION = $(shell '$(PYTHON)' -c 'import sys; print("%d.%d.%d" % sys.version_info[:3])' 2>/dev/null)
PYTHON_OLD = $(shell '$(PYTHON)' -c 'import sys; sys.exit(sys.version_info >= (3, 11))' 2>/dev/null && echo old)
PYTHON_PROBLEM = $(if $(PYTHON_VERSION),$(if $(PYTHON_OLD),$(PYTHON) is Python $(PYTHON_VERSION)),$(PYTHON) not found (or does not run))

# Two pip calls: dm-control goes in without its own requirements (see requirements-nodeps.txt).
$(BIN)/bench: pyproject.toml requirements-nodeps.txt
	$(if $(PYTHON_PROBLEM),$(error $(PYTHON_PROBLEM) (3.11, 3.12 and 3.13 are supported); pick one with e.g. `make test PYTHON=python3.12`))
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet -e '.[test,docs]'
	$(BIN)/pip install --quiet --no-deps -r requirements-nodeps.txt
	touch $@

.PHONY: setup validate test docs
setup: $(BIN)/bench

validate: setup
	$(BIN)/bench validate

test: setup
	$(BIN)/pytest -q

# The documentation site, offline, into site/ (open site/index.html).
docs: setup
	NO_MKDOCS_2_WARNING=1 $(BIN)/mkdocs build --strict
