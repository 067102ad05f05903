"""The scikit-build-core path, cheaply: pyproject.toml names the repository's CMakeLists.txt, and that project,
configured as scikit-build-core configures it (SKBUILD), builds the module alone and installs it into the wheel's
stochspec/ folder. The full `pip install ./python` builds the core again (minutes), so it is not run here
(docs/python.md)."""

import subprocess
import sys
import tomllib

from conftest import REPO


def test_pyproject_builds_the_module_from_the_repository():
    project = tomllib.loads((REPO / "python" / "pyproject.toml").read_text())
    assert project["build-system"]["build-backend"] == "scikit_build_core.build"
    sk = project["tool"]["scikit-build"]
    assert (REPO / "python" / sk["cmake"]["source-dir"]).resolve() == REPO
    assert sk["build"]["targets"] == ["_stochspec"] and sk["install"]["components"] == ["python"]
    assert (REPO / "python" / sk["wheel"]["packages"][0] / "__init__.py").is_file()


def test_skbuild_configures_the_module_alone(tmp_path):
    p = subprocess.run(["cmake", "-S", str(REPO), "-B", str(tmp_path), "-G", "Ninja", "-DSKBUILD=ON",
                        f"-DPython_EXECUTABLE={sys.executable}"], capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stdout + p.stderr
    targets = subprocess.run(["ninja", "-C", str(tmp_path), "-t", "targets", "all"], capture_output=True, text=True,
                             check=True).stdout
    assert "_stochspec" in targets and "stochspec_core" in targets
    assert "stochspec-view" not in targets and "stochspec_unit_tests" not in targets
    install = (tmp_path / "python" / "cmake_install.cmake").read_text()
    assert 'CMAKE_INSTALL_COMPONENT STREQUAL "python"' in install and "/stochspec/_stochspec" in install
