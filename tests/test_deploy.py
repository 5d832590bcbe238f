"""Issue 25: deploy/jupyterhub_config.py, the README's settings for a class's JupyterHub.

The config file is read as JupyterHub reads it (``c = get_config()``, a traitlets
Config) and its settings checked against the repository: the course map it opens
exists, the language is one the package has, the students' lab has no nbgrader tools,
each student has a user or container of their own, and the memory limit leaves room
above the measured use.
"""
import re
from pathlib import Path

import pytest
from traitlets.config import Config

from lecture_splines.i18n import LANGUAGES
from lecture_splines.teaching.lab import NBGRADER_LAB_EXTENSION

ROOT = Path(__file__).resolve().parents[1]
CONFIG = ROOT / "deploy" / "jupyterhub_config.py"


@pytest.fixture(scope="module")
def hub():
    c = Config()
    namespace = {"get_config": lambda: c, "__file__": str(CONFIG)}
    exec(compile(CONFIG.read_text(), str(CONFIG), "exec"), namespace)  # our own file, not input
    return c, namespace


def _mib(size: str) -> float:
    m = re.fullmatch(r"(\d+(?:\.\d+)?)([KMGT])", size)
    assert m, size
    return float(m.group(1)) * {"K": 1 / 1024, "M": 1, "G": 1024, "T": 1024 ** 2}[m.group(2)]


def test_the_hub_opens_the_course_map_in_the_classs_language(hub):
    c, ns = hub
    url = c.Spawner.default_url
    assert url.startswith("/lab/tree/") and (ROOT / url[len("/lab/tree/"):]).is_file(), url
    env = c.Spawner.environment
    assert env["LECTURE_SPLINES_LANG"] == ns["EDITION"] in LANGUAGES
    assert ("/pl/" in url) == (ns["EDITION"] == "pl")
    assert env["OPENBLAS_NUM_THREADS"] == "1"


def test_students_get_their_own_user_and_no_instructor_tools(hub):
    c, _ = hub
    spawner = c.JupyterHub.spawner_class
    assert spawner.split(".")[0] in {"dockerspawner", "kubespawner", "jupyterhub"}
    assert "SimpleLocalProcessSpawner" not in spawner  # one system user for all: nbgrader's exchange mixes them
    assert c.Spawner.environment["JUPYTER_CONFIG_DIR"]
    readme = (ROOT / "README.md").read_text()
    assert "--student /etc/jupyter-student" in CONFIG.read_text()
    assert NBGRADER_LAB_EXTENSION in readme


def test_memory_limit_is_above_the_measured_use(hub):
    c, ns = hub
    assert _mib(c.Spawner.mem_limit) >= 2 * ns["MEASURED_MIB_PER_USER"]
    assert _mib(c.Spawner.mem_guarantee) >= ns["MEASURED_MIB_PER_USER"]
    assert any(s["name"] == "idle-culler" for s in c.JupyterHub.services)
    readme = (ROOT / "README.md").read_text()
    assert f"{ns['MEASURED_MIB_PER_USER']} MiB" in readme  # the README says the same
