# Two commands do all set-up on a fresh machine: `make demo` and `make test`.
PYTHON ?= $(shell command -v python3.11 || command -v python3)
VENV   := .venv
BIN    := $(VENV)/bin
STORY  ?= stories/knockout.story
OUT    ?= out

.PHONY: demo test golden install clean

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip

$(VENV)/.installed: $(BIN)/python pyproject.toml
	$(BIN)/python -m pip install -q -e .
	touch $@

$(VENV)/.test-installed: $(VENV)/.installed
	$(BIN)/python -m pip install -q -e '.[test]'
	touch $@

install: $(VENV)/.installed

# The main job on the default story.
demo: $(VENV)/.installed
	mkdir -p $(OUT)
	$(BIN)/stagefight compile $(STORY) -o $(OUT)/knockout.json
	@echo "compiled story: $(OUT)/knockout.json"

# The whole suite.
test: $(VENV)/.test-installed
	$(BIN)/python -m pytest

# Regenerate the golden files on purpose (then review `git diff tests/golden`).
golden: $(VENV)/.test-installed
	$(BIN)/python -m tests.regenerate_golden

clean:
	rm -rf $(VENV) .cache $(OUT) .pytest_cache
