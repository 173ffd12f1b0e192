# Two commands on a fresh machine: `make reproduce` and `make test`.
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed

# Bytecode caches are written even where the shell asks not to: the test run starts a dozen
# Python processes, and pytest's rewritten test modules are cached the same way.
unexport PYTHONDONTWRITEBYTECODE

.PHONY: reproduce test bench lint clean venv docs browser

# The browser tests (tests/test_app.py) drive the system's Chromium: Playwright's own browser
# download is not reachable from these machines. Installed from Debian's packages if missing.
SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)

venv: $(STAMP)

# The venv is (re)built whenever pyproject.toml is newer than the last install.
$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e ".[dev]"
	touch $(STAMP)

browser:
	@command -v chromium > /dev/null || command -v chromium-browser > /dev/null || { \
	  echo "installing Chromium (Debian's chromium) for the browser tests"; \
	  $(SUDO) apt-get install -y -q chromium > /dev/null 2>&1 || { \
	    $(SUDO) apt-get update -q > /dev/null && \
	    $(SUDO) apt-get install -y -q chromium > /dev/null; }; }

reproduce: $(STAMP)
	MPLBACKEND=Agg $(BIN)/regensus reproduce --out results

# The documentation builds beside the tests (a test run leaves a core idle at times, and the
# build is mostly one process): its log is printed if it fails, and either failing fails.
test: $(STAMP) browser
	$(BIN)/ruff check src tests benchmarks tools
	$(BIN)/lint-imports
	@mkdir -p docs/_build
	@($(MAKE) --no-print-directory docs > docs/_build/docs.log 2>&1; \
	  echo $$? > docs/_build/docs.status) & \
	MPLBACKEND=Agg $(BIN)/python -m pytest -q -n 2 --dist loadgroup; tests=$$?; wait; \
	docs=$$(cat docs/_build/docs.status); \
	if [ "$$docs" != 0 ]; then cat docs/_build/docs.log; echo "make docs failed"; fi; \
	[ "$$tests" = 0 ] && [ "$$docs" = 0 ]

# the documentation site, warnings as errors (part of make test)
docs: $(STAMP)
	rm -rf docs/api  # autosummary's pages, regenerated: none left from a module since moved
	MPLBACKEND=Agg $(BIN)/sphinx-build -j 2 -W --keep-going -q -b html docs docs/_build/html

bench: $(STAMP) browser
	MPLBACKEND=Agg $(BIN)/python benchmarks/run.py

lint: $(STAMP)
	$(BIN)/ruff check src tests benchmarks tools
	$(BIN)/lint-imports

clean:
	rm -rf $(VENV) results build src/*.egg-info docs/_build docs/api docs/_generated docs/auto_examples
