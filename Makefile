# Quickstart: `make demo` and `make test` each create the virtual environment, install
# airshipsim with what that target needs, and run. `make test-fast` is the edit loop.
PYTHON ?= python3
VENV ?= .venv
BIN := $(VENV)/bin
DEV := $(VENV)/.installed-dev
DEMO := $(VENV)/.installed-demo
# JAX keeps compiled programs in ~/.cache/airshipsim/jax (AIRSHIPSIM_CACHE to move it) for the
# tests, the CLI and the GUI alike: a later run, even from a fresh clone, compiles less.

.PHONY: demo test test-fast lint docs bench fuzz clean

$(VENV)/bin/python:
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip

$(DEMO): pyproject.toml | $(VENV)/bin/python
	$(BIN)/python -m pip install --quiet -e ".[report]"
	touch $(DEMO)

$(DEV): pyproject.toml | $(VENV)/bin/python
	$(BIN)/python -m pip install --quiet -e ".[dev]"
	touch $(DEV) $(DEMO)

# demo: rerun every case study of the seed papers into one self-contained HTML file.
demo: $(DEMO)
	$(BIN)/airshipsim report --out out/report.html

# lint: style, the architecture (layers, no cycles, no private imports, annotations), types.
lint: $(DEV)
	$(BIN)/ruff check src tests bench examples docs/scripts tools
	$(BIN)/ruff format --check src tests bench examples docs/scripts tools
	$(BIN)/lint-imports
	$(BIN)/python tools/check_architecture.py
	$(BIN)/mypy

docs: $(DEV)
	$(BIN)/mkdocs build --strict --site-dir out/site

# pytest exits 5 when it collects no test: reported, not hidden.
test: $(DEV) lint docs
	$(BIN)/python -m pytest; rc=$$?; \
	if [ $$rc -eq 5 ]; then echo "pytest collected no tests"; fi; exit $$rc

# test-fast: everything but the tests marked slow (they still run in `make test`).
test-fast: $(DEV)
	$(BIN)/ruff check src tests
	$(BIN)/python -m pytest -m "not slow"

# fuzz: every file of the seeded vehicle-file fuzz set (tests/fuzz_vehicles.py); the tests run
# its first 300.
fuzz: $(DEV)
	cd tests && ../$(BIN)/python fuzz_vehicles.py

bench: $(DEV)
	$(BIN)/python bench/single.py

clean:
	rm -rf $(VENV) out .pytest_cache .cache
