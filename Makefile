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

SNAKEMAKE = PATH=$(CURDIR)/$(BIN):$$PATH $(BIN)/snakemake --workflow-profile workflow/profiles/default \
	--cores $(CORES) --configfile config/config.yaml

# Resumes after kill -9 or a power cut: the profile redoes incomplete jobs, and Snakemake's lock
# left by a killed run is released first -- safe because flock (freed by the kernel whatever
# kills its holder) proves that no other `make run` is using this folder.
run: $(STAMP)
	mkdir -p .snakemake
	flock -n -E 75 .snakemake/make-run.lock sh -c '$(SNAKEMAKE) --unlock > /dev/null 2>&1; $(SNAKEMAKE)' \
	  || { s=$$?; [ $$s -ne 75 ] || echo "make run: another make run is using this folder"; exit $$s; }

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
