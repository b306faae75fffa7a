# Quickstart targets: `make demo` and `make test` each create the virtual environment,
# install airshipsim with what it needs, and run.
PYTHON ?= python3
VENV ?= .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.installed-stamp

.PHONY: demo test lint bench clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e ".[dev]"
	touch $(STAMP)

# demo: rerun every case study of the seed papers into one self-contained HTML file.
demo: $(STAMP)
	$(BIN)/airshipsim report --out out/report.html

lint: $(STAMP)
	$(BIN)/ruff check src tests bench examples

# pytest exits 5 when it collects no test: reported, not hidden.
test: $(STAMP) lint
	$(BIN)/python -m pytest; rc=$$?; \
	if [ $$rc -eq 5 ]; then echo "pytest collected no tests"; fi; exit $$rc

bench: $(STAMP)
	$(BIN)/python -m pip install --quiet -e ".[dev,bench]"
	$(BIN)/python bench/single.py

clean:
	rm -rf $(VENV) out .pytest_cache
