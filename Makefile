# wavenb — build, workbook and test entry points (GNU make).
#
#   make .venv       create .venv from environment.txt (the lock) and install wavenb editable
#   make workbook    execute the notebooks whose inputs changed (in parallel where the data
#                    files allow), in place; they write data/ and figures/ (FORCE=1: all)
#   make deps        regenerate notebooks/deps.mk (which notebook waits for which)
#   make test        unit tests, doctests and nbval on the notebooks whose inputs changed since
#                    they last passed (stored outputs compared), pytest-xdist over TEST_JOBS
#                    workers (FORCE=1: every notebook)
#   make lab         JupyterLab on the notebooks, from its own .venv-lab (environment-lab.txt)
#   make test-other-cpu  nbval on every notebook as on another CPU (OTHER_CPU below)
#   make check-outputs  data/, figures/ and the notebooks' outputs against the committed ones,
#                    each within its stated tolerance (tools/check_outputs.py)
#   make generate    print the closed-form element from the sympy derivation (src/wavenb/model/_generated.py)
#   make bench       run every benchmark (benchmarks/run_all.py) into benchmarks/RESULTS.md
#   make lint        ruff on src, tests, benchmarks, tools, examples, and the import contracts
#                    of pyproject.toml (lint-imports)
#   make site        offline HTML site in site/ from the notebooks' stored outputs (no execution)
#   make browser-test  open every page of site/ in headless Chromium (tests_browser/)
#   make browser-deps  what browser-test needs: Debian's chromium, playwright in .venv; says
#                    what is missing and installs system packages only with INSTALL=1
#   make clean-venv  remove .venv

SHELL := bash
.SHELLFLAGS := -eu -o pipefail -c
.DEFAULT_GOAL := test
.DELETE_ON_ERROR:

VENV  := .venv
PY    := $(VENV)/bin/python
STAMP := $(VENV)/.installed
BOOTSTRAP_PYTHON ?= $(shell command -v python3.11 2>/dev/null || command -v python3)
# Parallel jobs for make workbook and make test (one per core by default; not nproc, which
# reports 1 under the OMP_NUM_THREADS=1 exported below, as in a nested make).
JOBS ?= $(shell getconf _NPROCESSORS_ONLN 2>/dev/null || echo 2)
# make test's pytest workers: one per core, as for make workbook.  One more (the choice until
# now, on the idea that a worker running a notebook leaves its core idle while the kernel
# computes) was slower here: make test FORCE=1 took 98 s wall and 188 s CPU with 3 workers
# against 86 s and 157 s with 2, and the unit tests alone 133 s CPU against 112 s: every worker
# imports and collects the whole suite, and three processes compete for two cores.
TEST_JOBS ?= $(JOBS)

NOTEBOOKS = $(sort $(wildcard notebooks/[0-9][0-9]*_*.ipynb))

# Deterministic, headless, and the venv's own Jupyter kernel for every recipe.  BLAS runs on
# one thread: a threaded BLAS may sum in a different order, which changes the last bits of a
# result and so the bytes of data files and figures (the stored outputs are reproduced byte
# for byte only with a fixed thread count), and the numerics are batches of small matrices,
# for which threads cost far more than they give (a batched 120x120 solve took 0.5 s with two
# competing OpenBLAS threads against 0.6 ms with one).  Parallelism comes from running
# notebooks and test workers side by side (JOBS) instead.
# Bytecode caches are allowed even where the environment forbids them (some CI images export
# PYTHONDONTWRITEBYTECODE=1): without them every kernel, worker and command-line subprocess
# compiles the package from source again (0.2 s a process here); __pycache__ is git-ignored.
unexport PYTHONDONTWRITEBYTECODE
export PYTHONHASHSEED := 0
export SOURCE_DATE_EPOCH := 0
export OMP_NUM_THREADS := 1
export OPENBLAS_NUM_THREADS := 1
export MKL_NUM_THREADS := 1
export JUPYTER_PLATFORM_DIRS := 1
# The venv's own kernel spec (python3, installed by make .venv) for the notebook runner.
export JUPYTER_PATH := $(CURDIR)/$(VENV)/share/jupyter
export JUPYTER_PREFER_ENV_PATH := 1

# nbval runs each notebook in a kernel of the Python that runs pytest (the venv's).
NBVAL_FLAGS := --nbval --nbval-current-env --nbval-sanitize-with notebooks/sanitize.cfg \
	-p no:cacheprovider

.PHONY: .venv workbook test test-other-cpu check-outputs bench lint clean-venv nb nbval generate site \
	browser-test browser-deps lab

.venv: $(STAMP)

# --clear: the venv is exactly the lock, whatever an older lock had installed there.
$(STAMP): environment.txt pyproject.toml
	@test -n "$(BOOTSTRAP_PYTHON)" || { echo "no python3.11 or python3 found" >&2; exit 1; }
	"$(BOOTSTRAP_PYTHON)" -m venv --clear $(VENV)
	$(PY) -m pip install --upgrade pip
	$(PY) -m pip install -r environment.txt
	$(PY) -m pip install --no-deps -e .
	$(PY) -m ipykernel install --sys-prefix --name python3
	touch $@

# Skipping what has not changed.  A notebook's inputs are its own file, the package's code, the
# lock and the runner (NB_INPUTS), and the data files it reads, which other notebooks write:
# notebooks/deps.mk (generated from wavenb.paper.datafiles; make deps; a test keeps it current)
# says which notebook reads what another writes, as rules over $(NB)<stem>.  make workbook
# executes a notebook when one of its inputs is newer than its stamp in build/stamps/workbook/
# (or the stamp is missing, as in a fresh clone); make test runs nbval on a notebook when one
# of its inputs or a data file is newer than its stamp in build/stamps/nbval/.  FORCE=1 runs
# them all.  The stamps are git-ignored and written only after success.
NB_INPUTS  := $(sort $(shell find src/wavenb -name '*.py')) environment.txt tools/execute_notebook.py
WB_STAMPS  := build/stamps/workbook
NBV_STAMPS := build/stamps/nbval
NB_STEMS    = $(basename $(notdir $(NOTEBOOKS)))
NB := $(WB_STAMPS)/
-include notebooks/deps.mk

# make workbook: every notebook whose inputs changed, JOBS at a time; a notebook waits for the
# notebooks that write the data files it reads.  The notebooks fall in two groups, each made by
# a sub-make of its own that shares the JOBS slots: those a data file ties together (NB_FIRST,
# the ones the others wait for, from deps.mk, and NB_WAITING, the ones that wait), and the
# free ones.  One make over all of them starved the chain every tied notebook waits for
# (05a, 05b, 06): make goes on down its list when a goal waits, so each free slot went to the
# next free notebook and 05b started only after 12 and 15 had run.  With two groups, each
# holds a slot of its own (the chain runs at once and without a break), and the tied group takes
# the second slot when the free group is done.  Each notebook is executed in memory and written
# back atomically (tools/execute_notebook.py), so a failure or Ctrl-C leaves it unchanged; make
# stops at the first failure, and exits non-zero on Ctrl-C.  benchmarks/RESULTS.md has the
# measured times.
RUN_NOTEBOOK = $(CPU_ENV) $(PY) tools/execute_notebook.py
WB_TIED = $(filter $(NB_STEMS),$(NB_FIRST)) \
	$(filter-out $(NB_FIRST),$(filter $(NB_STEMS),$(NB_WAITING)))
WB_FREE = $(filter-out $(NB_FIRST) $(NB_WAITING),$(NB_STEMS))
WB_MAKE = $(MAKE) --no-print-directory --output-sync=target $(if $(or $(FORCE),$(CPU)),-B)

workbook: $(STAMP)
	@if [ -z "$(NOTEBOOKS)" ]; then echo "workbook: no notebooks/NN_*.ipynb yet, nothing to execute"; exit 0; fi
	@start=$$(date +%s); \
	$(MAKE) --no-print-directory -j$(JOBS) workbook-tied workbook-free; \
	echo "workbook: done in $$(( $$(date +%s) - start )) s with $(JOBS) jobs"

# a group's sub-make on its notebooks' stamps (none: nothing to do, not make's default goal)
WB_GROUP = $(if $(1),$(WB_MAKE) $(addprefix $(WB_STAMPS)/,$(1)),:)
workbook-tied: $(STAMP)
	+@$(call WB_GROUP,$(WB_TIED))
workbook-free: $(STAMP)
	+@$(call WB_GROUP,$(WB_FREE))
.PHONY: workbook-tied workbook-free

# A notebook whose execution gives back the stored notebook byte for byte is left untouched, and
# (on this machine's own CPU, not under CPU=other) its nbval stamp is touched as well: a fresh
# kernel has just reproduced every stored output exactly, which is more than nbval checks, so
# make test after make workbook does not execute it again.  Data files that a rerun reproduces
# keep their times too (wavenb.io.atomic_write_bytes), so they do not make those stamps stale.
$(WB_STAMPS)/%: notebooks/%.ipynb $(NB_INPUTS)
	@$(RUN_NOTEBOOK) $< $(if $(CPU),,--reproduced $(NBV_STAMPS)/$*)
	@mkdir -p $(@D) && touch $@

deps: $(STAMP)
	$(PY) -m wavenb.paper.datafiles --make > notebooks/deps.mk

# make test: the unit tests, the doctests of the package and strict nbval on the notebooks
# whose inputs changed (all of them in a fresh clone), in one pytest run spread over TEST_JOBS
# pytest-xdist workers.  --dist loadscope keeps the cells of a notebook together and in order
# on one worker (nbval runs them in one kernel).  The stamps of the notebooks checked are
# written only when the whole run passes.
# WAVENB_OUTPUTS=check: the notebooks compute and print everything but write no figure or
# data file (wavenb.io.writes_outputs): nbval compares text, whose figure lines carry a digest
# of the plotted data, so re-rendering the figures was wasted time, and a test run on a CPU
# with other round-off leaves data/ as it was.  make workbook writes them.
$(NBV_STAMPS)/%: notebooks/%.ipynb $(NB_INPUTS) notebooks/sanitize.cfg $(wildcard data/*)
	@echo $<
nbval-stale: $(addprefix $(NBV_STAMPS)/,$(NB_STEMS))
.PHONY: nbval-stale

test: $(STAMP)
	@start=$$(date +%s); \
	stale=$$($(MAKE) -s --no-print-directory -j1 $(if $(FORCE),-B) nbval-stale); \
	echo "test: nbval on $$(echo $$stale | wc -w) of $(words $(NOTEBOOKS)) notebooks (the others are unchanged since they passed; FORCE=1 checks all)"; \
	WAVENB_OUTPUTS=check $(PY) -m pytest -n $(TEST_JOBS) --dist loadscope \
		$(NBVAL_FLAGS) $$stale tests --doctest-modules src/wavenb; \
	mkdir -p $(NBV_STAMPS); for nb in $$stale; do touch $(NBV_STAMPS)/$$(basename $$nb .ipynb); done; \
	echo "test: passed in $$(( $$(date +%s) - start )) s with $(TEST_JOBS) jobs"

# make test-other-cpu: nbval on every notebook with the round-off of another CPU.  The stored
# outputs must pass nbval on any x86-64 CPU, and a CPU change alters the last bits of sums and
# products (SIMD width, fused multiply-adds).  OTHER_CPU makes this machine round differently:
# OpenBLAS's Sandy Bridge kernels (AVX without FMA, in NumPy's and SciPy's OpenBLAS alike) and
# NumPy without its x86-64-v3/v4 loops; both only ever fall back to older instructions, so it
# runs on any x86-64 machine.  docs/cross-cpu.md says how it was chosen and what it checks.
# CPU=other runs make workbook, nb and nbval the same way (make workbook CPU=other, then make
# test, is the reverse check).
OTHER_CPU := OPENBLAS_CORETYPE=SandyBridge NPY_DISABLE_CPU_FEATURES="X86_V3 X86_V4 AVX512_ICL AVX512_SPR"
CPU_ENV = $(if $(filter other,$(CPU)),$(OTHER_CPU))
test-other-cpu: $(STAMP)
	@start=$$(date +%s); \
	$(OTHER_CPU) WAVENB_OUTPUTS=check $(PY) -m pytest -p no:cacheprovider -n $(TEST_JOBS) \
		--dist loadscope $(NBVAL_FLAGS) $(NOTEBOOKS); \
	echo "test-other-cpu: passed in $$(( $$(date +%s) - start )) s with $(TEST_JOBS) jobs"

# make check-outputs: after make workbook (on any CPU), every tracked file of data/, figures/
# and notebooks/ against its committed version (git HEAD): exit 0 only when every difference
# is within the file's stated tolerance (wavenb.paper.datafiles.DATA_FILES; the rules for
# figures and notebook text are in tools/check_outputs.py).  It names each file that moved.
check-outputs: $(STAMP)
	$(PY) tools/check_outputs.py

# One notebook at a time while developing: make nb NB=notebooks/05_x.ipynb ; make nbval NB=...
nb: $(STAMP)
	$(RUN_NOTEBOOK) "$(NB)"

nbval: $(STAMP)
	$(CPU_ENV) WAVENB_OUTPUTS=check $(PY) -m pytest $(NBVAL_FLAGS) "$(NB)"

generate: $(STAMP)
	$(PY) -m wavenb.symbolic.codegen

bench: $(STAMP)
	$(PY) benchmarks/run_all.py

# lint-imports: the layers, the reference's fence and no cycles ([tool.importlinter] in
# pyproject.toml; --no-cache: no cache folder in the tree, and the graph takes under a second).
LINT_IMPORTS = $(VENV)/bin/lint-imports --no-cache --no-logo

lint: $(STAMP)
	$(PY) -m ruff check $(wildcard src tests benchmarks tools tests_browser examples)
	$(LINT_IMPORTS)

clean-venv:
	rm -rf $(VENV)

# --- offline site and its browser test -------------------------------------------------------
# The site's MathJax is the npm package mathjax, pinned here (the README names it): npm installs
# it into a git-ignored folder and the builder copies it into site/.  The browser test drives
# Debian's chromium with the playwright package (requirements-browser.txt, into .venv; never
# 'playwright install', which downloads a browser of its own).  Nothing is installed outside
# the repository unless INSTALL=1 is given: without it a missing npm or chromium stops make
# with what is missing and the command that installs it.  .ci/run passes INSTALL=1.
MATHJAX_VERSION := 3.2.2
SITE_DEPS       := build/site-deps
MATHJAX_PKG     := $(SITE_DEPS)/node_modules/mathjax
MATHJAX_STAMP   := $(MATHJAX_PKG)/.installed-$(MATHJAX_VERSION)
BROWSER_STAMP   := $(VENV)/.browser-installed
CHROMIUM        := /usr/bin/chromium
# $(call need,WHAT,TEST,DEBIAN PACKAGE): run TEST; if it fails, install the package with
# apt-get under INSTALL=1, else say what is missing and stop.
need = if ! $(2); then \
	  if [ "$(INSTALL)" = 1 ]; then echo "installing $(1): apt-get install -y $(3)"; \
	    apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y $(3); \
	  else echo "missing: $(1). Install it with 'apt-get install $(3)' (Debian, as root)," \
	    "or run make again with INSTALL=1 to have it do that." >&2; exit 1; fi; fi

$(MATHJAX_STAMP):
	@$(call need,npm (it fetches the site's MathJax),command -v npm >/dev/null,npm)
	npm install --prefix $(SITE_DEPS) --no-save --no-package-lock --no-audit --no-fund mathjax@$(MATHJAX_VERSION)
	touch $@

site: $(STAMP) $(MATHJAX_STAMP)
	$(PY) tools/build_site.py --mathjax $(MATHJAX_PKG) --out site

$(BROWSER_STAMP): requirements-browser.txt $(STAMP)
	@$(call need,Chromium at $(CHROMIUM) (the browser test drives it),[ -x $(CHROMIUM) ],chromium)
	$(PY) -m pip install -r requirements-browser.txt -c environment.txt
	touch $@

browser-deps: $(BROWSER_STAMP)

browser-test: site $(BROWSER_STAMP)
	$(PY) -m pytest -p no:cacheprovider tests_browser

# --- JupyterLab, in a venv of its own -----------------------------------------------------------
# Lab (environment-lab.txt: the lock plus JupyterLab) lives apart from .venv, so that make test
# and make workbook run in the lean lock.
LAB_VENV  := .venv-lab
LAB_STAMP := $(LAB_VENV)/.installed

$(LAB_STAMP): environment.txt environment-lab.txt pyproject.toml
	@test -n "$(BOOTSTRAP_PYTHON)" || { echo "no python3.11 or python3 found" >&2; exit 1; }
	"$(BOOTSTRAP_PYTHON)" -m venv --clear $(LAB_VENV)
	$(LAB_VENV)/bin/python -m pip install -r environment-lab.txt
	$(LAB_VENV)/bin/python -m pip install --no-deps -e .
	$(LAB_VENV)/bin/python -m ipykernel install --sys-prefix --name python3
	touch $@

lab: $(LAB_STAMP)
	JUPYTER_PATH=$(CURDIR)/$(LAB_VENV)/share/jupyter $(LAB_VENV)/bin/jupyter lab notebooks/
