# conda / mamba / Binder environment. Kept consistent with pyproject.toml by
# tests/test_environment.py: every dependency of every extra (lab, teach, dev) is listed
# here too: a conda environment is the lecturer's and the tests' (see README, Conda).
name: lecture-splines
channels:
  - conda-forge
dependencies:
  - python>=3.11
  - pip
  - numpy>=1.24
  - scipy>=1.10
  - sympy>=1.12
  - matplotlib>=3.7
  - ipywidgets>=8.0
  - anywidget>=0.9
  - jupyterlab>=4.0
  - jupyterlab-slideshow>=0.3.4
  - jupyter-server-mathjax>=0.2.6
  - nbconvert>=7.0
  - nbgrader>=0.9.6
  # dev: tests and the peers they compare against
  - pytest>=7.4
  - nbval>=0.11
  - hypothesis>=6.80
  - splines>=0.3
  - geomdl>=5.3
  - playwright>=1.40
  - babel>=2.12
  - jupyter-book>=1,<2
  - pip:
      - -e .
