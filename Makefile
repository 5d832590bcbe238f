# Two commands for a newcomer: `make lab` and `make test`.
# Each creates .venv if it is missing and installs the package into it (uv when it
# is on PATH, plain pip otherwise).
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
PORT   ?= 8888
# USE_UV=0 forces the plain-pip path even where uv is installed.
USE_UV ?= $(shell command -v uv >/dev/null 2>&1 && echo 1 || echo 0)
# One BLAS thread: the tall-skinny products here are slower with more (see notes).
export OPENBLAS_NUM_THREADS ?= 1
export PYTHONHASHSEED := 0
export UV_PYTHON_DOWNLOADS := never
export UV_COMPILE_BYTECODE := 1

NBVAL_FLAGS := --nbval --nbval-current-env --nbval-sanitize-with tests/nbval_sanitize.cfg

.PHONY: help site lab lab-pl lab-lecturer test test-fast notebooks derivations catalog handouts notes bench exercises assignments grade venv clean

help: ## this list of targets
	@echo "make TARGET  (the first run of lab/test creates .venv; see README.md)"
	@awk -F':[^#]*## ' '/^[a-z-]+:.*## / {printf "  %-13s %s\n", $$1, $$2}' $(firstword $(MAKEFILE_LIST))

venv: $(STAMP) ## create .venv with everything (the test install: .[dev])
# JupyterLab settings for the lecture room (jupyterlab/overrides.json: no news toast or
# update check, larger text while a deck is presented), as the environment's defaults.
LAB_OVERRIDES := $(VENV)/share/jupyter/lab/settings/overrides.json

# Three installs, each a superset of the one before (pyproject.toml's extras):
#   LAB_STAMP    .[lab]    what a student needs: the package, JupyterLab, the demos' widgets,
#                          the deck extension (make lab, make lab-pl, make exercises)
#   TEACH_STAMP  .[teach]  + the lecturer's tools: nbgrader, handouts (Chromium via
#                          Playwright), catalogs (Babel), the website (jupyter-book, MathJax 3)
#   STAMP        .[dev]    + the test tools and the peers the tests compare against (make test)
LAB_STAMP   := $(VENV)/.installed-lab
TEACH_STAMP := $(VENV)/.installed-teach
SOURCES := pyproject.toml setup.py lecture_splines/_sorted_eval.c jupyterlab/overrides.json
define install
	@if [ "$(USE_UV)" = 1 ]; then \
	  [ -x $(BIN)/python ] || uv venv --python $(PYTHON) $(VENV); \
	  VIRTUAL_ENV=$(CURDIR)/$(VENV) uv pip install -e '.[$(1)]'; \
	else \
	  [ -x $(BIN)/python ] || $(PYTHON) -m venv $(VENV); \
	  $(BIN)/python -m pip install --upgrade pip; \
	  $(BIN)/python -m pip install -e '.[$(1)]'; \
	fi
	@mkdir -p $(dir $(LAB_OVERRIDES)) && cp jupyterlab/overrides.json $(LAB_OVERRIDES)
endef

$(LAB_STAMP): $(SOURCES)
	$(call install,lab)
	@touch $(LAB_STAMP)

# (MathJax 3 for the website: an npm tarball, fetched once here and checked, see site.py)
$(TEACH_STAMP): $(SOURCES)
	$(call install,teach)
	$(BIN)/python -m lecture_splines.teaching.site --fetch-mathjax
	@touch $(LAB_STAMP) $(TEACH_STAMP)

$(STAMP): $(SOURCES)
	$(call install,dev)
	$(BIN)/python -m lecture_splines.teaching.site --fetch-mathjax
	@touch $(LAB_STAMP) $(TEACH_STAMP) $(STAMP)

# Decks: jupyterlab-slideshow (notebook toolbar button / "Start Deck"); see README.
# A clean start (lecture_splines/teaching/lab.py): JupyterLab's workspaces and user settings
# live in this clone (.venv/lab/, ignored by git), the saved workspace is dropped and a
# deck left presenting is switched off, so Lab opens at the course map every time.
LAB_STATE      := $(VENV)/lab
LAB_WORKSPACES := $(LAB_STATE)/workspaces
LAB_SETTINGS   := $(LAB_STATE)/user-settings
LAB_CMD := $(BIN)/jupyter lab --notebook-dir=notebooks --ServerApp.ip=127.0.0.1 --port=$(PORT) \
	  $$( [ "$$(id -u)" = 0 ] && echo --allow-root )
# The students' lab has no nbgrader instructor tools (menu, Create Assignment, Formgrader,
# Validate): a config folder of this clone's own, STUDENT_CONFIG, disables them.
# `make lab-lecturer` is the same lab with every nbgrader tool.
STUDENT_CONFIG := $(LAB_STATE)/config-student
lab: $(LAB_STAMP) ## the students' JupyterLab at the course map, English (installs .[lab] the first time)
	$(BIN)/python -m lecture_splines.teaching.lab $(LAB_SETTINGS) $(LAB_WORKSPACES) --student $(STUDENT_CONFIG)
	JUPYTERLAB_SETTINGS_DIR=$(CURDIR)/$(LAB_SETTINGS) JUPYTERLAB_WORKSPACES_DIR=$(CURDIR)/$(LAB_WORKSPACES) \
	  JUPYTER_CONFIG_DIR=$(CURDIR)/$(STUDENT_CONFIG) \
	  $(LAB_CMD) --LabApp.default_url=/lab/tree/00_index.ipynb

LECTURER_WORKSPACES := $(LAB_STATE)/workspaces-lecturer
LECTURER_CONFIG := $(LAB_STATE)/config-lecturer
lab-lecturer: $(TEACH_STAMP) ## the lecturer's JupyterLab: the same, with nbgrader's tools (installs .[teach])
	$(BIN)/python -m lecture_splines.teaching.lab $(LAB_SETTINGS) $(LECTURER_WORKSPACES) --lecturer $(LECTURER_CONFIG)
	JUPYTERLAB_SETTINGS_DIR=$(CURDIR)/$(LAB_SETTINGS) JUPYTERLAB_WORKSPACES_DIR=$(CURDIR)/$(LECTURER_WORKSPACES) \
	  JUPYTER_CONFIG_DIR=$(CURDIR)/$(LECTURER_CONFIG) \
	  $(LAB_CMD) --LabApp.default_url=/lab/tree/00_index.ipynb

# The Polish edition: JupyterLab's own interface in Polish (language pack
# jupyterlab-language-pack-pl-PL, installed into .venv on first use; its own settings
# folder, so `make lab` stays English), figures and feedback in Polish
# (LECTURE_SPLINES_LANG=pl), opened at the Polish course map notebooks/pl/00_index.ipynb.
PL_SETTINGS := $(VENV)/share/jupyter/lab/user-settings-pl
PL_WORKSPACES := $(LAB_STATE)/workspaces-pl
lab-pl: $(LAB_STAMP) ## the students' JupyterLab in Polish, at the Polish course map
	@$(BIN)/python -c "import jupyterlab_language_pack_pl_PL" 2>/dev/null || \
	  if [ "$(USE_UV)" = 1 ]; then VIRTUAL_ENV=$(CURDIR)/$(VENV) uv pip install 'jupyterlab-language-pack-pl-PL>=4.0'; \
	  else $(BIN)/python -m pip install 'jupyterlab-language-pack-pl-PL>=4.0'; fi
	@mkdir -p $(PL_SETTINGS)/@jupyterlab/translation-extension
	@echo '{"locale": "pl_PL"}' > $(PL_SETTINGS)/@jupyterlab/translation-extension/plugin.jupyterlab-settings
	$(BIN)/python -m lecture_splines.teaching.lab $(PL_SETTINGS) $(PL_WORKSPACES) --student $(STUDENT_CONFIG)
	JUPYTERLAB_SETTINGS_DIR=$(CURDIR)/$(PL_SETTINGS) JUPYTERLAB_WORKSPACES_DIR=$(CURDIR)/$(PL_WORKSPACES) \
	  JUPYTER_CONFIG_DIR=$(CURDIR)/$(STUDENT_CONFIG) LECTURE_SPLINES_LANG=pl $(LAB_CMD) --LabApp.default_url=/lab/tree/pl/00_index.ipynb

# Unit, property, doctest and browser tests, then the notebooks' stored outputs (nbval).
test: $(STAMP) ## every test: unit, property, doctests, browser, then nbval on the notebooks (installs .[dev])
	$(BIN)/python -m pytest -p no:cacheprovider --doctest-modules lecture_splines
	$(BIN)/python -m pytest -p no:cacheprovider tests
	$(BIN)/python -m pytest -p no:cacheprovider $(NBVAL_FLAGS) notebooks

test-fast: $(STAMP) ## the tests without a browser and without nbval (a few minutes)
	$(BIN)/python -m pytest -p no:cacheprovider --doctest-modules lecture_splines
	$(BIN)/python -m pytest -p no:cacheprovider -m "not browser" tests

# Both languages: make the Polish notebooks from the English ones and their
# translations (translations/pl), the exercises and solutions from assignments/source
# (nbgrader), then re-execute every notebook from a fresh kernel and store its outputs
# (widget state not stored, so diffs stay small).
derivations: $(STAMP) ## derive the SymPy formulas afresh into symbolic/derived.pickle, their numpy code into generated_code.json
	$(BIN)/python -c 'import sys; from lecture_splines.symbolic import _store; sys.exit(_store.main())'
	$(BIN)/python -c 'import sys; from lecture_splines import codegen; sys.exit(codegen.main())'

notebooks: $(TEACH_STAMP) derivations ## rebuild the Polish notebooks and the exercises, re-execute every notebook
	$(BIN)/python -m lecture_splines.teaching.notebook_i18n build
	$(BIN)/python -m lecture_splines.teaching.course
	$(BIN)/python -m lecture_splines.teaching.execute_notebooks notebooks/0*.ipynb notebooks/pl/0*.ipynb

# The message catalogues (lecture_splines/locale): collect the strings the code uses,
# merge them into the .po files, compile the .mo files. Translate the new entries, rerun.
catalog: $(TEACH_STAMP) ## update the Polish message catalogs from the English strings
	$(BIN)/python -m lecture_splines.teaching.catalog

# A PDF handout of each topic notebook (01-06) from its stored outputs, in handouts/
# (English) and handouts/pl/ (Polish)
# (headless Chromium prints nbconvert's HTML; MathJax from jupyter-server-mathjax).
handouts: $(TEACH_STAMP) ## the PDF handouts of notebooks 01-06, both languages, into handouts/
	$(BIN)/python -m lecture_splines.teaching.handouts --out handouts

# The lecturer's speaker notes: notes/NN_name.pdf (English) and notes/pl/ (Polish), per
# slide of each deck 01-06 its title, a thumbnail of it and its notes (headless Chromium).
notes: $(TEACH_STAMP) ## the speaker-notes PDF of each deck 01-06, both languages, into notes/
	$(BIN)/python -m lecture_splines.teaching.notes --out notes

bench: $(STAMP) ## the speed ratios against the peers (benchmarks/), with their targets
	$(BIN)/python -m benchmarks

# Your own copy of the exercises in student/: never overwrites a notebook already there
# (EDITION=pl: the Polish exercises).
EDITION ?= en
exercises: $(LAB_STAMP) ## your own copy of the exercises in student/ (EDITION=pl: the Polish ones)
	$(BIN)/python -m lecture_splines.exercises.copy \
	  $(if $(filter pl,$(EDITION)),notebooks/pl/exercises,notebooks/exercises) student

# Regenerate notebooks/exercises and notebooks/solutions from assignments/source (nbgrader),
# and the Polish ones (notebooks/pl/...) from assignments/pl/source.
assignments: $(TEACH_STAMP) ## regenerate the exercise and solution notebooks from assignments/source
	$(BIN)/python -m lecture_splines.teaching.notebook_i18n build assignments
	$(BIN)/python -m lecture_splines.teaching.course

# Grade SUBMISSIONS=DIR (<student_id>/<assignment>/<notebook>.ipynb) on JOBS cores:
# DIR/grades.csv and DIR/feedback/. No JupyterHub, no network. Each notebook runs in a
# sandbox (bubblewrap) and every check outside it; without bubblewrap it refuses, unless
# UNSANDBOXED=1 (a class you trust: the notes then say the grades were made without isolation).
JOBS ?= $(shell nproc 2>/dev/null || echo 1)
# EDITION=pl: the Polish edition was handed out (Polish feedback).
grade: $(TEACH_STAMP) ## grade SUBMISSIONS=DIR in a sandbox: grades.csv and feedback pages
	@[ -n "$(SUBMISSIONS)" ] || { echo "usage: make grade SUBMISSIONS=DIR [JOBS=N] [EDITION=pl] [UNSANDBOXED=1]"; exit 2; }
	$(BIN)/python -m lecture_splines.teaching.grade "$(SUBMISSIONS)" --jobs $(JOBS) --language $(EDITION)

# The course as a static website in site/ (ignored by git), both languages, offline;
# builds the handouts first when handouts/ is missing (lecture_splines/teaching/site.py).
site: $(TEACH_STAMP) ## the course as a static website in site/, both languages, offline
	@[ -d handouts ] || $(MAKE) --no-print-directory handouts
	$(BIN)/python -m lecture_splines.teaching.site --out site --handouts handouts

clean: ## remove .venv and the test caches
	rm -rf $(VENV) .pytest_cache .hypothesis
