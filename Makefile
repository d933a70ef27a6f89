# The two set-up commands of the README: `make run` (main job) and `make test` (tests).
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
CORES ?= 2
TEST_WORKERS ?= 2
STAMP := $(VENV)/.installed

.PHONY: run test lint dry-run bench clean system-deps

$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/pip install --quiet --upgrade pip
	$(BIN)/pip install --quiet -e '.[dev,slurm]'
	touch $(STAMP)

run: $(STAMP)
	PATH=$(CURDIR)/$(BIN):$$PATH $(BIN)/snakemake --cores $(CORES) --configfile config/config.yaml

# The report test opens the HTML report in Debian's headless Chromium: install it when missing
# (as root, e.g. in CI); elsewhere say how.
system-deps:
	@command -v chromium >/dev/null || { \
	  if [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null; then \
	    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null; \
	  else echo "note: install Debian's chromium for the report test (sudo apt-get install chromium)"; fi; }

test: $(STAMP) system-deps
	$(BIN)/lint-imports --no-cache --no-logo  # the layer rules of docs/architecture.md (pyproject.toml)
	PATH=$(CURDIR)/$(BIN):$$PATH $(BIN)/python -m pytest -q -n $(TEST_WORKERS) --dist loadgroup --no-loadscope-reorder

lint: $(STAMP)
	$(BIN)/snakemake --lint

dry-run: $(STAMP)
	$(BIN)/snakemake -n --configfile config/config.yaml

bench: $(STAMP)
	$(BIN)/python bench/run_all.py

clean:
	rm -rf results .snakemake logs reports/index.html
