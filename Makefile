# grafcet2smv — the two commands a user needs:
#   make verify PLAN=examples/package_handover.json
#   make test
# Everything runs inside .venv, created and filled on first use (stamped).

PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
PLAN   ?= examples/package_handover.json
ARGS   ?=

.PHONY: verify test lint typecheck bench clean help

help:
	@echo "make verify PLAN=path/to/plan.json   verify a mission plan"
	@echo "make test                            run the test suite"
	@echo "make lint | typecheck | bench | clean"

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e ".[sim,owl,dev]"
	touch $(STAMP)

verify: $(STAMP)
	$(BIN)/grafcet2smv verify $(PLAN) $(ARGS)

test: $(STAMP)
	$(BIN)/python -m pytest $(ARGS)

lint: $(STAMP)
	$(BIN)/ruff check grafcet2smv tests bench

typecheck: $(STAMP)
	$(BIN)/mypy

bench: $(STAMP)
	$(BIN)/python bench/run_all.py

clean:
	rm -rf $(VENV) .pytest_cache .mypy_cache .ruff_cache .hypothesis
