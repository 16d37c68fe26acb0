# Two commands do all set-up on a fresh machine: `make demo` and `make test`.
PYTHON ?= $(shell command -v python3.11 || command -v python3)
VENV   := .venv
BIN    := $(VENV)/bin
STORY  ?= stories/knockout.story
OUT    ?= out

.PHONY: demo test lint golden install system-deps clean

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip

# With the `fast` extra (numba: the planner's penetration kernel compiled, the same plans about twice as
# fast at depth 4); without it, or with STAGEFIGHT_NO_NUMBA=1, the numpy kernel gives the same bytes.
$(VENV)/.installed: $(BIN)/python pyproject.toml
	$(BIN)/python -m pip install -q -e '.[fast]'
	touch $@

# The test extra pulls in every optional extra (lsp: pygls; usd: usd-core).  With npm, VS Code's TextMate engine
# too (editors/vscode), so that tests/test_grammar.py also paints the stories as VS Code does; without
# npm that one test skips and says so.
$(VENV)/.test-installed: $(VENV)/.installed
	$(BIN)/python -m pip install -q -e '.[test]'
	@if command -v npm >/dev/null 2>&1; then \
	  npm install --prefix editors/vscode --no-audit --no-fund --silent \
	    || echo "npm install in editors/vscode failed; the VS Code grammar test will skip"; \
	else echo "no npm: the VS Code grammar test will skip (the grammar is still tested in Python)"; fi
	touch $@

install: $(VENV)/.installed

# Offscreen GL (Mesa's EGL) and Chromium for the report's browser test, from Debian's packages.
# Installed only when missing and when we may (root with apt-get); otherwise the tests that need
# them skip and say which packages to install.
system-deps:
	@missing=""; \
	[ -e /usr/lib/x86_64-linux-gnu/libEGL.so.1 ] || [ -e /usr/lib/aarch64-linux-gnu/libEGL.so.1 ] || missing="$$missing libegl1 libgl1 libgl1-mesa-dri"; \
	command -v chromium >/dev/null 2>&1 || missing="$$missing chromium"; \
	if [ -n "$$missing" ]; then \
	  if [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then \
	    echo "installing Debian packages:$$missing"; \
	    (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $$missing >/dev/null) \
	      || echo "could not install$$missing; the tests that need them will skip"; \
	  else echo "missing Debian packages:$$missing (tests that need them will skip)"; fi; \
	fi

# The main job on the default story: compile, plan, render into $(OUT)/.
demo: $(VENV)/.installed
	$(BIN)/stagefight render $(STORY) -o $(OUT)

# The whole suite: the layer contracts and ruff first (seconds), then the tests.
test: $(VENV)/.test-installed system-deps lint
	$(BIN)/python -m pytest

# The import contracts of pyproject.toml ([tool.importlinter]: the layers of docs/architecture.md)
# and ruff.  Both run, so that one run reports both.
lint: $(VENV)/.test-installed
	@status=0; $(BIN)/lint-imports || status=1; $(BIN)/ruff check . || status=1; exit $$status

# Regenerate the golden files on purpose: compiled stories and plan summaries (then review `git diff tests/golden`).
golden: $(VENV)/.test-installed
	$(BIN)/python -m tests.regenerate_golden

clean:
	rm -rf $(VENV) .cache $(OUT) .pytest_cache
