# seacue: two commands do all the set-up.
#   make demo   create .venv if needed, install seacue, run the built-in demo
#   make test   the same set-up, then the linters, the type checker and the whole test suite
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed

.PHONY: demo test lint bench soak fuzz clean venv

venv: $(STAMP)

$(STAMP): pyproject.toml
	@$(PYTHON) -c 'import sys; sys.exit(0 if sys.version_info >= (3, 11) else "seacue needs Python 3.11 or newer")'
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --upgrade pip
	$(BIN)/python -m pip install -e '.[dev]'
	touch $(STAMP)

demo: $(STAMP)
	$(BIN)/seacue demo

lint: $(STAMP)
	$(BIN)/ruff check src tests benchmarks fuzz
	$(BIN)/ruff format --check src tests benchmarks fuzz
	$(BIN)/python -m mypy

test: lint
	$(BIN)/python -m pytest -q -m "not soak"

bench: $(STAMP)
	@for f in benchmarks/*.py; do echo "== $$f"; $(BIN)/python $$f || exit 1; done

soak: $(STAMP)
	$(BIN)/python -m pytest -q -m soak

# Coverage-guided fuzzing of the network decoders (atheris); FUZZ_SECONDS bounds the run.
FUZZ_SECONDS ?= 120
fuzz: $(STAMP)
	$(BIN)/python -m pip install -q -e '.[fuzz]'
	$(BIN)/python fuzz/fuzz_decoders.py -max_total_time=$(FUZZ_SECONDS) -print_final_stats=1

clean:
	rm -rf $(VENV) .pytest_cache .ruff_cache build dist src/*.egg-info
