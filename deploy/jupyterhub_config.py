"""A JupyterHub for this course: the settings a university's Hub needs (README, "Deploying
for a class"). Checked by tests/test_deploy.py; adapt the marked lines to your Hub.

The image: the conda environment of environment.yml (repo2docker / Binder build it as it
is), the repository cloned to /srv/lecture-splines, `pip install -e .` done in the image
and the lecture room settings installed:
    cp jupyterlab/overrides.json $CONDA_PREFIX/share/jupyter/lab/settings/
    python -m lecture_splines.teaching.lab --student /etc/jupyter-student
Each student then gets the notebooks as their own copy (`make exercises` for the
exercises), never a shared folder.
"""
import os

c = get_config()  # noqa: F821 - JupyterHub provides it

COURSE = "/srv/lecture-splines"  # where the image holds the repository  (adapt)
EDITION = "pl"  # the class is Polish: "pl"; an English class: "en"

# --- one system user (or container) per student -----------------------------------
# nbgrader's exchange keys submissions by the *system* user: one shared user would make
# one student's submission overwrite another's. A container per student
# (DockerSpawner / KubeSpawner, the university's usual setup) or real Unix users.
c.JupyterHub.spawner_class = "dockerspawner.DockerSpawner"  # or "kubespawner.KubeSpawner"  (adapt)
c.DockerSpawner.image = "lecture-splines:2026"  # built from environment.yml  (adapt)
c.DockerSpawner.remove = True

# --- what a student's server starts with ------------------------------------------
index = "notebooks/pl/00_index.ipynb" if EDITION == "pl" else "notebooks/00_index.ipynb"
c.Spawner.notebook_dir = COURSE
c.Spawner.default_url = f"/lab/tree/{index}"  # the course map, never a deck
c.Spawner.environment = {
    "LECTURE_SPLINES_LANG": EDITION,  # figures, reports and feedback in the class's language
    "OPENBLAS_NUM_THREADS": "1",  # small problems: one BLAS thread each (see README, speed)
    "JUPYTER_CONFIG_DIR": "/etc/jupyter-student",  # the students' lab: no nbgrader instructor tools
}

# --- memory and CPU per student -----------------------------------------------------
# Measured here with eight users: about 360 MiB each (≈170 MiB the server, ≈190 MiB a
# kernel running notebook 02), about 5 CPU-seconds per run of 02. A limit of 1 GiB leaves
# room for a second kernel; 200 students: plan ~128 GiB RAM and ~32 cores.
MEASURED_MIB_PER_USER = 360
c.Spawner.mem_limit = "1G"
c.Spawner.mem_guarantee = "512M"
c.Spawner.cpu_limit = 1.0

# --- idle servers stopped (a class leaves many tabs open) -------------------------------
c.JupyterHub.services = [{
    "name": "idle-culler",
    "command": ["python3", "-m", "jupyterhub_idle_culler", "--timeout=3600"],
}]
c.JupyterHub.load_roles = [{
    "name": "idle-culler",
    "scopes": ["list:users", "read:users:activity", "read:servers", "delete:servers"],
    "services": ["idle-culler"],
}]

# --- the network: the Hub's proxy is the only way in --------------------------------
c.JupyterHub.bind_url = os.environ.get("HUB_BIND_URL", "http://127.0.0.1:8000")  # behind the university's TLS proxy  (adapt)
