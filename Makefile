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

.PHONY: lab lab-pl test test-fast notebooks catalog handouts notes bench exercises assignments grade venv clean

venv: $(STAMP)

# JupyterLab settings for the lecture room (jupyterlab/overrides.json: no news toast or
# update check, larger text while a deck is presented), as the environment's defaults.
LAB_OVERRIDES := $(VENV)/share/jupyter/lab/settings/overrides.json

$(STAMP): pyproject.toml setup.py lecture_splines/_sorted_eval.c jupyterlab/overrides.json
	@if [ "$(USE_UV)" = 1 ]; then \
	  [ -x $(BIN)/python ] || uv venv --python $(PYTHON) $(VENV); \
	  VIRTUAL_ENV=$(CURDIR)/$(VENV) uv pip install -e '.[dev]'; \
	else \
	  [ -x $(BIN)/python ] || $(PYTHON) -m venv $(VENV); \
	  $(BIN)/python -m pip install --upgrade pip; \
	  $(BIN)/python -m pip install -e '.[dev]'; \
	fi
	@mkdir -p $(dir $(LAB_OVERRIDES)) && cp jupyterlab/overrides.json $(LAB_OVERRIDES)
	@touch $(STAMP)

# Decks: jupyterlab-slideshow (notebook toolbar button / "Start Deck"); see README.
# A clean start (lecture_splines/teaching/lab.py): JupyterLab's workspaces and user settings
# live in this clone (.venv/lab/, ignored by git), the saved workspace is dropped and a
# deck left presenting is switched off, so Lab opens at the course map every time.
LAB_STATE      := $(VENV)/lab
LAB_WORKSPACES := $(LAB_STATE)/workspaces
LAB_SETTINGS   := $(LAB_STATE)/user-settings
LAB_CMD := $(BIN)/jupyter lab --notebook-dir=notebooks --ServerApp.ip=127.0.0.1 --port=$(PORT) \
	  $$( [ "$$(id -u)" = 0 ] && echo --allow-root )
lab: $(STAMP)
	$(BIN)/python -m lecture_splines.teaching.lab $(LAB_SETTINGS) $(LAB_WORKSPACES)
	JUPYTERLAB_SETTINGS_DIR=$(CURDIR)/$(LAB_SETTINGS) JUPYTERLAB_WORKSPACES_DIR=$(CURDIR)/$(LAB_WORKSPACES) \
	  $(LAB_CMD) --LabApp.default_url=/lab/tree/00_index.ipynb

# The Polish edition: JupyterLab's own interface in Polish (language pack
# jupyterlab-language-pack-pl-PL, installed into .venv on first use; its own settings
# folder, so `make lab` stays English), figures and feedback in Polish
# (LECTURE_SPLINES_LANG=pl), opened at the Polish course map notebooks/pl/00_index.ipynb.
PL_SETTINGS := $(VENV)/share/jupyter/lab/user-settings-pl
PL_WORKSPACES := $(LAB_STATE)/workspaces-pl
lab-pl: $(STAMP)
	@$(BIN)/python -c "import jupyterlab_language_pack_pl_PL" 2>/dev/null || \
	  if [ "$(USE_UV)" = 1 ]; then VIRTUAL_ENV=$(CURDIR)/$(VENV) uv pip install 'jupyterlab-language-pack-pl-PL>=4.0'; \
	  else $(BIN)/python -m pip install 'jupyterlab-language-pack-pl-PL>=4.0'; fi
	@mkdir -p $(PL_SETTINGS)/@jupyterlab/translation-extension
	@echo '{"locale": "pl_PL"}' > $(PL_SETTINGS)/@jupyterlab/translation-extension/plugin.jupyterlab-settings
	$(BIN)/python -m lecture_splines.teaching.lab $(PL_SETTINGS) $(PL_WORKSPACES)
	JUPYTERLAB_SETTINGS_DIR=$(CURDIR)/$(PL_SETTINGS) JUPYTERLAB_WORKSPACES_DIR=$(CURDIR)/$(PL_WORKSPACES) \
	  LECTURE_SPLINES_LANG=pl $(LAB_CMD) --LabApp.default_url=/lab/tree/pl/00_index.ipynb

# Unit, property, doctest and browser tests, then the notebooks' stored outputs (nbval).
test: $(STAMP)
	$(BIN)/python -m pytest -p no:cacheprovider --doctest-modules lecture_splines
	$(BIN)/python -m pytest -p no:cacheprovider tests
	$(BIN)/python -m pytest -p no:cacheprovider $(NBVAL_FLAGS) notebooks

test-fast: $(STAMP)
	$(BIN)/python -m pytest -p no:cacheprovider --doctest-modules lecture_splines
	$(BIN)/python -m pytest -p no:cacheprovider -m "not browser" tests

# Both languages: make the Polish notebooks from the English ones and their
# translations (translations/pl), the exercises and solutions from assignments/source
# (nbgrader), then re-execute every notebook from a fresh kernel and store its outputs
# (widget state not stored, so diffs stay small).
notebooks: $(STAMP)
	$(BIN)/python -m lecture_splines.teaching.notebook_i18n build
	$(BIN)/python -m lecture_splines.teaching.course
	$(BIN)/python -m lecture_splines.teaching.execute_notebooks notebooks/0*.ipynb notebooks/pl/0*.ipynb

# The message catalogues (lecture_splines/locale): collect the strings the code uses,
# merge them into the .po files, compile the .mo files. Translate the new entries, rerun.
catalog: $(STAMP)
	$(BIN)/python -m lecture_splines.teaching.catalog

# A PDF handout of each topic notebook (01-06) from its stored outputs, in handouts/
# (English) and handouts/pl/ (Polish)
# (headless Chromium prints nbconvert's HTML; MathJax from jupyter-server-mathjax).
handouts: $(STAMP)
	$(BIN)/python -m lecture_splines.teaching.handouts --out handouts

# The lecturer's speaker notes: notes/NN_name.pdf (English) and notes/pl/ (Polish), per
# slide of each deck 01-06 its title, a thumbnail of it and its notes (headless Chromium).
notes: $(STAMP)
	$(BIN)/python -m lecture_splines.teaching.notes --out notes

bench: $(STAMP)
	$(BIN)/python -m benchmarks

# Your own copy of the exercises in student/: never overwrites a notebook already there
# (EDITION=pl: the Polish exercises).
EDITION ?= en
exercises: $(STAMP)
	$(BIN)/python -m lecture_splines.exercises.copy \
	  $(if $(filter pl,$(EDITION)),notebooks/pl/exercises,notebooks/exercises) student

# Regenerate notebooks/exercises and notebooks/solutions from assignments/source (nbgrader),
# and the Polish ones (notebooks/pl/...) from assignments/pl/source.
assignments: $(STAMP)
	$(BIN)/python -m lecture_splines.teaching.notebook_i18n build assignments
	$(BIN)/python -m lecture_splines.teaching.course

# Grade SUBMISSIONS=DIR (<student_id>/<assignment>/<notebook>.ipynb) on JOBS cores:
# DIR/grades.csv and DIR/feedback/. No JupyterHub, no network. Each notebook runs in a
# sandbox (bubblewrap) and every check outside it; without bubblewrap it refuses, unless
# UNSANDBOXED=1 (a class you trust: the notes then say the grades were made without isolation).
JOBS ?= $(shell nproc 2>/dev/null || echo 1)
# EDITION=pl: the Polish edition was handed out (Polish feedback).
grade: $(STAMP)
	@[ -n "$(SUBMISSIONS)" ] || { echo "usage: make grade SUBMISSIONS=DIR [JOBS=N] [EDITION=pl] [UNSANDBOXED=1]"; exit 2; }
	$(BIN)/python -m lecture_splines.teaching.grade "$(SUBMISSIONS)" --jobs $(JOBS) --language $(EDITION)

clean:
	rm -rf $(VENV) .pytest_cache .hypothesis
